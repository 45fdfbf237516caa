# The report's figure 8: learn to turn toward the target colour (inputs: 5 image sectors, left to right).
class: webot
script: seek
names: {input: ['V bin 1 (left)', V bin 2, V bin 3, V bin 4, 'V bin 5 (right)'], output: [left wheel, right wheel]}   # what the nodes stand for
tasks:
  - mode: training-backpropagation
    epochs: 10000
    error_threshold: 0.001
    input:
      - '0 0 0 0 0'
      - '0 0 1 0 0'
      - '0 0 0 0 1'
      - '0 0 0 1 1'
      - '1 1 0 0 0'
      - '1 0 0 0 0'
      - '0 1 1 1 0'
      - '0 1 1 0 0'
      - '0 0 1 1 0'
      - '1 1 1 1 1'
    output:
      - '0 0'
      - '1 1'
      - '1 .3'
      - '1 .7'
      - '.7 1'
      - '.3 1'
      - '1 1'
      - '.9 1'
      - '1 .9'
      - '1 1'
  - mode: testing
    input:
      - '0 0 0 0 0'
      - '0 0 1 0 0'
      - '0 0 0 0 1'
      - '0 0 0 1 1'
      - '1 1 0 0 0'
      - '1 0 0 0 0'
      - '0 1 1 1 0'
      - '0 1 1 0 0'
      - '0 0 1 1 0'
      - '1 1 1 1 1'
    output:
      - '0 0'
      - '1 1'
      - '1 .3'
      - '1 .7'
      - '.7 1'
      - '.3 1'
      - '1 1'
      - '.9 1'
      - '1 .9'
      - '1 1'
