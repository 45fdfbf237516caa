# Layer 3: with the target out of sight, look around now and then: turn on the spot (left
# wheel back, right wheel forward) while it is time to look; between looks, with a wall
# seen on one side in the last few seconds, curve gently towards it (0.15 against 0.3, so
# the robot follows the wall and goes round its end); quiet otherwise, so that the
# avoidance layer and the bias drive on, and the seek layer takes control when the target
# is in view.  Inputs: [target in view, time to look around, wall on the left, wall on
# the right] (see epuck_control/wander.py); the two walls are never 1 together.
class: webot
script: wander
names: {input: [target in view, look around, wall on the left, wall on the right], output: [left wheel, right wheel]}
tasks:
  - mode: training-backpropagation
    epochs: 20000
    error_threshold: 0.0002
    input:
      - '0 0 0 0'
      - '0 0 1 0'
      - '0 0 0 1'
      - '0 1 0 0'
      - '0 1 1 0'
      - '0 1 0 1'
      - '1 0 0 0'
      - '1 0 1 0'
      - '1 0 0 1'
      - '1 1 0 0'
      - '1 1 1 0'
      - '1 1 0 1'
    output:
      - '0 0'
      - '0.15 0.3'
      - '0.3 0.15'
      - '-1 1'
      - '-1 1'
      - '-1 1'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
  - mode: testing
    input:
      - '0 0 0 0'
      - '0 0 1 0'
      - '0 0 0 1'
      - '0 1 0 0'
      - '0 1 1 0'
      - '0 1 0 1'
      - '1 0 0 0'
      - '1 0 1 0'
      - '1 0 0 1'
      - '1 1 0 0'
      - '1 1 1 0'
      - '1 1 0 1'
    output:
      - '0 0'
      - '0.15 0.3'
      - '0.3 0.15'
      - '-1 1'
      - '-1 1'
      - '-1 1'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
      - '0 0'
