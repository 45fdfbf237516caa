# The report's figure 9: 2-2-1 network for XOR. The input size comes from the case.
layers:
  input:
    activation_function: linear
    bias_node: true
  hidden:
    size: 2
    activation_function: logistic
    bias_node: true
  output:
    size: 1
    activation_function: linear
links:
  input_hidden:
    pre: input
    post: hidden
    connection_type: full
    learning_rate: 0.2
    weights:
      - 0.3
      - 0.7
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    learning_rate: 0.2
    weights:
      - 0.3
      - 0.7
order:
  - input
  - hidden
  - output
