# Evolve layer 2 (the report's 5-5-2 seek network, its inputs the camera's five V bins of
# the target colour thresholded) inside the full controller, with the evolved avoidance
# network as layer 1 (`make evolve` passes --option avoid_network=...): CMA-ES from the
# report's trained network, fitness epuck-seek on the same 16 training worlds.
class: webot
script: seek
names: {input: ['V bin 1 (left)', V bin 2, V bin 3, V bin 4, 'V bin 5 (right)'], output: [left wheel, right wheel]}
tasks:
  - mode: training-evolution
    fitness: epuck-seek
    options: {budget_s: 60.0, world_seed: 1000}
    generations: 30
    population: 12
    episodes: 16
    sigma: 0.03
    seed: 2
