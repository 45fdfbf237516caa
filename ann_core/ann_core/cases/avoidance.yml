# The report's figure 7: learn obstacle avoidance (inputs ps5 ps6 ps7 ps0 ps1 ps2, left to right; outputs: the two wheel suggestions).
class: webot
script: avoidance
names: {input: [ps5, ps6, ps7, ps0, ps1, ps2], output: [left wheel, right wheel]}   # what the nodes stand for
tasks:
  - mode: training-backpropagation
    epochs: 3000
    error_threshold: 0.001
    input:
      - '0 0 0 0 0 0' # no walls
      - '1 0 0 0 0 0' # left side wall
      - '1 1 0 0 0 0' # left side, left wall
      - '0 1 1 0 0 0' # left, front wall
      - '0 0 1 1 0 0' # front wall
      - '0 1 1 1 1 0' # corner
      - '1 1 1 1 1 1' # hypercorner
      - '0 0 0 1 1 0' # right, front wall
      - '0 0 0 0 1 1' # right, right side wall
      - '0 0 0 0 0 1' # right side wall
    output:
      - '0 0'
      - '1 .7'
      - '1 .5'
      - '1 -.3'
      - '1 -1'
      - '1 -1'
      - '1 -1'
      - '-.3 1'
      - '.5 1'
      - '.7 1'
  - mode: testing
    input:
      - '0 0 0 0 0 0' # no walls
      - '1 0 0 0 0 0' # left side wall
      - '1 1 0 0 0 0' # left side, left wall
      - '0 1 1 0 0 0' # left, front wall
      - '0 0 1 1 0 0' # front wall
      - '0 1 1 1 1 0' # corner
      - '1 1 1 1 1 1' # hypercorner
      - '0 0 0 1 1 0' # right, front wall
      - '0 0 0 0 1 1' # right, right side wall
      - '0 0 0 0 0 1' # right side wall
    output:
      - '0 0'
      - '1 .7'
      - '1 .5'
      - '1 -.3'
      - '1 -1'
      - '1 -1'
      - '1 -1'
      - '-.3 1'
      - '.5 1'
      - '.7 1'
