# Evolve layer 1 (the report's 6-6-2 avoidance network, its inputs ps5 ps6 ps7 ps0 ps1 ps2
# thresholded) inside the full controller: CMA-ES from the report's trained network
# (`make evolve` starts it with --net ann_core/networks/avoidance.net.yml), fitness
# epuck-avoid (epuck_gym/fitness.py) on 36 generated training worlds; the network kept is the one that does best on 27
# validation worlds of every family (other worlds again).
class: webot
script: avoidance
names: {input: [ps5, ps6, ps7, ps0, ps1, ps2], output: [left wheel, right wheel]}
tasks:
  - mode: training-evolution
    fitness: epuck-avoid
    options:
      # the crowded and the walled-in families more often: that is where the report's networks fail
      families: [open-10, behind, corridor, open-6, facing-wall, open-10, movable, colors, behind, open-2, open-10, corridor]
      world_seed: 1000
      budget_s: 60.0
      anchor_penalty: 1.0           # the behaviour change from the start costs (epuck_gym/fitness.py): episodes
                                    # cannot see the rare inputs, so a change has to pay for itself
      collision_penalty: 1.0
    generations: 20
    population: 10
    episodes: 36
    validation: 27                # each generation's best also on 27 other worlds, every family: these choose the network kept
    sigma: 0.03
    seed: 1
