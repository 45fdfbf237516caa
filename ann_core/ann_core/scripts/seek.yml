# The report's figure 11: 5-5-2 seek network (layer 2 of the controller).
layers:
  input:
    size: 5
    activation_function: linear
    bias_node: true
  hidden:
    size: 5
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
      - 0.3
      - 0.7
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    display: false
    learning_rate: 0.3
    weights:
      - 0.3
      - 0.7
order:
  - input
  - hidden
  - output
