format: ann_core-network
version: 1
meta: {case: ann_core/cases/seek.yml, script: seek, seed: 0, trained_epochs: 1135, input_names: ['V bin 1 (left)', V bin 2, V bin 3, V bin 4, 'V bin 5 (right)'], output_names: [left wheel, right wheel]}
order: [input, hidden, output]
layers:
  input: {size: 5, activation_function: linear, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
    max_settling_rounds: 50, active_during_training: true}
  hidden: {size: 5, activation_function: logistic, gain: 1.0, threshold: 0.0, bias_node: true, quiescence_threshold: 1.0e-06,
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
    - [0.5203084013201403, 1.2827836807399786, 0.15716461118458244, -0.45684243322473533, -0.27814295711321674,
      -0.2888965818014007]
    - [1.3570830091257025, 0.6040426293241079, 2.5106651418571584, 1.9520314747992378, 0.7877026754150884,
      -0.14297320172578862]
    - [1.297827855855845, -1.0774318568423535, 0.294779528829506, -1.728870269106496, -0.6094363714991042,
      -1.469600424487026]
    - [0.04689721418432096, -0.12314226772822744, 0.111025312798946, -0.5400190005468176, 0.35755856554818166,
      -0.6237975829508349]
    - [0.6778530868748414, 2.120495629184944, 2.1333749093796173, -0.5604762839775661, 1.9163408473567922,
      -0.10322107781827401]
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
    - [-1.172290031192368, 0.22937836432924427, 0.021875409310543457, -0.1468592570421571, 2.321797937017901,
      -0.6582839737616053]
    - [0.21953779813930727, 1.8136733970301082, 1.360475609288751, -0.5035610859277088, 0.2928056958582334,
      -1.1523934914768126]
