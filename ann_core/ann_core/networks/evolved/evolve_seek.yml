# Evolve layer 2 (the report's 5-5-2 seek network, its inputs the camera's five V bins of
# the target colour thresholded) inside the full controller, with the evolved avoidance
# network as layer 1 (`make evolve` passes --option avoid_network=...): CMA-ES from the
# report's trained network, fitness epuck-seek on the same 36 training worlds and 45 validation worlds.
class: webot
script: seek
names: {input: ['V bin 1 (left)', V bin 2, V bin 3, V bin 4, 'V bin 5 (right)'], output: [left wheel, right wheel]}
tasks:
  - mode: training-evolution
    fitness: epuck-seek
    options:
      # the crowded and the walled-in families more often: that is where the report's networks fail
      families: [open-10, behind, corridor, open-6, facing-wall, open-10, movable, colors, behind, open-2, open-10, corridor]
      world_seed: 1000
      budget_s: 60.0
      collision_penalty: 2.0        # twice the avoidance case's: a seek layer that steers for a target
                                    # seen past a wall's end must learn not to scrape it
    generations: 12
    population: 10
    episodes: 36
    validation: 45                # each generation's best also on 45 other worlds, every family: these choose the network kept
    sigma: 0.03
    seed: 2
