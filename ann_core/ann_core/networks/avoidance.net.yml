format: ann_core-network
version: 1
meta: {case: ann_core/cases/avoidance.yml, script: avoidance, seed: 0, trained_epochs: 911, input_names: [ps5, ps6, ps7, ps0, ps1, ps2], output_names: [left wheel, right wheel]}
order: [input, hidden, output]
layers:
  input: {size: 6, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  hidden: {size: 6, activation_function: logistic, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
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
    learning_rate: 0.1
    learning_rule: backprop
    plastic: true
    display: true
    weights:
    - [0.7764069254716321, -0.536607732258962, -0.44006042094076364, -1.0647472727062417, -0.7526605369906176,
      0.8440042129996039, -0.6228174791074161]
    - [0.8040054348103197, 0.31752206783139897, 0.800471475538206, 0.17252400434420329, -0.1338094711814146,
      0.7990504772976698, -0.23460527755346305]
    - [0.7470262148648926, -0.49859824123171903, 1.377589967642997, 0.8778471641294431, 0.19768832084097085,
      -0.3931686042201784, -0.8624239127114091]
    - [2.073515511043676, 1.8658327771107532, 1.00884249516379, 0.7659881156197204, 1.4379859038963958,
      1.9267048329165766, -0.21385975755602496]
    - [1.1897756032033224, 1.4825237172154309, 3.373941020882978, -1.1601913256802687, -0.6433755753851192,
      0.9918254177483132, 0.7060263755073157]
    - [0.3299465652988967, 0.3764172387218922, 0.29986437367605245, 0.7260632523724697, 0.4494071805151432,
      0.3588346173126739, -1.1330435917159811]
  hidden_output:
    pre: hidden
    post: output
    connection_type: full
    connection_probability: 0.5
    connection_seed: 0
    arcs: null
    learning_rate: 0.1
    learning_rule: backprop
    plastic: true
    display: true
    weights:
    - [0.6102653201431911, -0.20816436935350863, 0.9919290379576742, 1.140039953974657, 1.6056825656991818,
      -0.777530075019583, -1.8083923465664546]
    - [1.9969743999360028, 0.1560001676541992, -1.0429825495103744, 2.5248624759520397, -2.4969948364189047,
      -1.2630229317275088, 0.39450478925243454]
