# Defaults for every property a script or case file may leave out.
# The keys here are also the complete list of keys a script or case may use.
layer:
  size: null                    # the input layer's size may come from the case's input rows
  activation_function: linear   # linear, logistic (sigmoid), tanh, step (threshold), relu (positive-linear)
  gain: 1.0                     # f is applied to gain * (u - threshold)
  threshold: 0.0
  bias_node: false              # a constant-1 node feeding every link that leaves this layer
  quiescence_threshold: 1.0e-6  # a recurrent layer settles when no activation moves more than this
  max_settling_rounds: 50       # ... or after this many rounds
  active_during_training: true  # false: the layer is silent (outputs 0) during training tasks
link:
  pre: null
  post: null
  connection_type: full         # full, one-to-one, triangular, stochastic, custom
  connection_probability: 0.5   # stochastic only: chance that an arc exists
  connection_seed: 0            # stochastic only: seed of the arc pattern
  arcs: null                    # custom only: list of [pre, post, weight]; pre may be 'bias'
  learning_rate: 0.1
  learning_rule: backprop       # backprop, hebbian, oja, none
  plastic: true                 # false: the link never learns
  weights: [-0.5, 0.5]          # a number, a random range [low, high], or a matrix (post x pre[+bias])
  display: true                 # show this link's weights in `ann_core show`
task:
  mode: testing                 # training-backpropagation, training-hebbian, training-evolution, training-reinforce, testing
  epochs: 1000
  error_threshold: 0.01         # a testing task without one uses the last training task's
  input: null
  output: null
  # training-evolution and training-reinforce only (CMA-ES or REINFORCE over the plastic weights; ann_core/evolution.py)
  fitness: null                 # the fitness provider's name: `python -m ann_core fitnesses` lists them
  options: null                 # the provider's options (its defaults otherwise)
  generations: 20
  population: 10                # candidates per generation
  episodes: 1                   # episodes per candidate (the same ones for every candidate)
  validation: 0                 # other episodes that choose the network kept (0: the training fitness chooses)
  resample: false               # true: every generation trains on episodes of its own (needs validation)
  sigma: 0.3                    # CMA-ES's initial step size, in weight units (training-reinforce: the policy's output noise)
  seed: 0                       # of the search (the network's own seed is train's --seed)
  # training-reinforce only (REINFORCE with a baseline; see ann_core/policy_gradient.py)
  learning_rate: 0.02           # the length of each update, in weight units
  noise: always                 # or nonzero-input: no noise (and no score term) on steps whose input is all zero
