# Layer 3, the report's further work: "a wandering behaviour ... occasionally turn around in
# order to look at its surroundings", and between looks follow the wall last seen.  4-6-2:
# inputs [target in view, time to look around, wall on the left, wall on the right].
layers:
  input:
    size: 4
    activation_function: linear
    bias_node: true
  hidden:
    size: 6
    activation_function: logistic
    bias_node: true
  output:
    size: 2
    activation_function: linear
links:
  input_hidden:
    pre: input
    post: hidden
    connection_type: full
    display: false
    learning_rate: 0.3
    weights:
      - -1.0
      - 1.0
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    display: false
    learning_rate: 0.3
    weights:
      - -1.0
      - 1.0
order:
  - input
  - hidden
  - output
