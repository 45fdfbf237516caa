# training-reinforce on the learned fusion network, from the imitation's (epuck_gym/learn.py)
class: webot
script: fusion-net
names: {input: ['avoid left', 'avoid right', 'seek left', 'seek right'], output: ['left wheel', 'right wheel']}
tasks:
  - mode: training-reinforce
    fitness: epuck-learned-fusion
    options: {budget_s: 40.0}      # networks: the avoid and seek networks beside this file, the shipped ones
    generations: 10
    population: 4
    episodes: 12
    validation: 18
    sigma: 0.1
    learning_rate: 0.03
    seed: 0
