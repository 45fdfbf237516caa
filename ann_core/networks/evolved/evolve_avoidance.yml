# Evolve layer 1 (the report's 6-6-2 avoidance network, its inputs ps5 ps6 ps7 ps0 ps1 ps2
# thresholded) inside the full controller: CMA-ES from the report's trained network
# (`make evolve` starts it with --net ann_core/networks/avoidance.net.yml), fitness
# epuck-avoid (epuck_gym/fitness.py) on 16 generated training worlds, two of each family.
class: webot
script: avoidance
names: {input: [ps5, ps6, ps7, ps0, ps1, ps2], output: [left wheel, right wheel]}
tasks:
  - mode: training-evolution
    fitness: epuck-avoid
    options: {budget_s: 60.0, world_seed: 1000}
    generations: 30
    population: 12
    episodes: 16
    sigma: 0.03
    seed: 1
