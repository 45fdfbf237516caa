format: ann_core-network
version: 1
meta:
  case: ann_core/cases/wander.yml
  script: wander
  seed: 0
  trained_epochs: 1700
  input_names: [target in view, look around]
  output_names: [left wheel, right wheel]
  error_history:
    task 1:
    - [1, 3.71763]
    - [100, 0.390153]
    - [200, 0.124393]
    - [300, 0.0653158]
    - [400, 0.0414869]
    - [500, 0.0283092]
    - [600, 0.019891]
    - [700, 0.0141486]
    - [800, 0.010114]
    - [900, 0.00724303]
    - [1000, 0.00518935]
    - [1100, 0.00371762]
    - [1200, 0.00266251]
    - [1300, 0.00190621]
    - [1400, 0.0013643]
    - [1500, 0.000976169]
    - [1600, 0.000698285]
    - [1700, 0.000272609]
order: [input, hidden, output]
layers:
  input: {size: 2, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  hidden: {size: 3, activation_function: logistic, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  output: {size: 2, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: false, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
links:
  input_hidden:
    pre: input
    post: hidden
    connection_type: full
    connection_probability: 0.5
    connection_seed: 0
    arcs: null
    learning_rate: 0.3
    learning_rule: backprop
    plastic: true
    display: false
    weights:
    - [3.170009646132239, -2.71307846446939, 2.96232565720553]
    - [-3.3884923217007783, 2.9463732690658393, -3.067734342881213]
    - [0.4294475276981261, -0.2698464582879915, -0.46204228023920796]
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    connection_probability: 0.5
    connection_seed: 0
    arcs: null
    learning_rate: 0.3
    learning_rule: backprop
    plastic: true
    display: false
    weights:
    - [1.1555024582820768, -1.4854404577981, -1.244240029059333, -0.5452199624307966]
    - [-1.211594311189498, 1.3643921682610538, 0.9250060173847506, 0.7428926164644631]
