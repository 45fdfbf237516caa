# the learned controller's seek network (epuck_gym/learn.py)
layers:
  input: {size: 8, activation_function: linear, bias_node: true}
  hidden: {size: 24, activation_function: logistic, bias_node: true}
  output: {size: 2, activation_function: linear}
links:
  input_hidden:
    pre: input
    post: hidden
    connection_type: full
    learning_rate: 0.01
    weights: [-0.5, 0.5]
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    learning_rate: 0.01
    weights: [-0.5, 0.5]
order: [input, hidden, output]
