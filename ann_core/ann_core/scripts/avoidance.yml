# The report's figure 10: 6-6-2 avoidance network (layer 1 of the controller).
layers:
  input:
    size: 6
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
    display: true
    weights:
      - 0.3
      - 0.7
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    display: true
    weights:
      - 0.3
      - 0.7
order:
  - input
  - hidden
  - output
