# Layer 3: with the target out of sight, look around now and then: turn on the spot (left
# wheel back, right wheel forward) while it is time to look; quiet otherwise, so that the
# avoidance layer and the bias drive on, and the seek layer takes control when the target
# is in view.  Inputs: [target in view, time to look around] (see wander_node/layer.py).
class: webot
script: wander
names: {input: [target in view, look around], output: [left wheel, right wheel]}
tasks:
  - mode: training-backpropagation
    epochs: 20000
    error_threshold: 0.0005
    input:
      - '0 0'
      - '0 1'
      - '1 0'
      - '1 1'
    output:
      - '0 0'
      - '-1 1'
      - '0 0'
      - '0 0'
  - mode: testing
    input:
      - '0 0'
      - '0 1'
      - '1 0'
      - '1 1'
    output:
      - '0 0'
      - '-1 1'
      - '0 0'
      - '0 0'
