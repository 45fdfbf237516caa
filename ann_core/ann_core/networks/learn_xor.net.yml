format: ann_core-network
version: 1
meta: {case: ann_core/cases/learn_xor.yml, script: learn_xor, seed: 1, trained_epochs: 2149}
order: [input, hidden, output]
layers:
  input: {size: 2, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  hidden: {size: 2, activation_function: logistic, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  output: {size: 1, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: false, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
links:
  input_hidden:
    pre: input
    post: hidden
    connection_type: full
    connection_probability: 0.5
    connection_seed: 0
    arcs: null
    learning_rate: 0.2
    learning_rule: backprop
    plastic: true
    display: true
    weights:
    - [-3.3333473238376405, -4.8137467138548855, 0.326318911165021]
    - [-1.4200240664342265, -1.5576469076127997, 1.5670985382977851]
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    connection_probability: 0.5
    connection_seed: 0
    arcs: null
    learning_rate: 0.2
    learning_rule: backprop
    plastic: true
    display: true
    weights:
    - [-3.440837266615831, 3.1115713825680635, -0.5586057378699373]
