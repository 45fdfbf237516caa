# REINFORCE (training-reinforce, ann_core/policy_gradient.py) on the report's 6-6-2
# avoidance network, inside the full controller without the arbiter's reflex (there every
# collision is the network's own doing), from the report's trained network:
#   python -m ann_core train ann_core/networks/evolved/reinforce_avoidance.yml \
#       --net ann_core/networks/avoidance.net.yml -o out/reinforce/avoidance.net.yml --plot out/reinforce/avoidance.png
# The README's "Learning by the policy gradient" measures this case (about 4 min on 2 cores).
class: webot
script: avoidance
names: {input: [ps5, ps6, ps7, ps0, ps1, ps2], output: [left wheel, right wheel]}
tasks:
  - mode: training-reinforce
    fitness: epuck-avoid
    options:
      # the training worlds of evolve_avoidance.yml
      families: [open-10, behind, corridor, open-6, facing-wall, open-10, movable, colors, behind, open-2, open-10, corridor]
      world_seed: 1000
      budget_s: 60.0
      controllers: [no-reflex]
      collision_penalty: 1.0
    generations: 20               # updates
    population: 8                 # rollouts of each episode per update; their mean score is the episode's baseline
    episodes: 24
    validation: 54                # each update's weights also on 54 other worlds, every family: these choose the network kept
    sigma: 0.1                    # the policy's noise on each output
    learning_rate: 0.03           # the length of each update, in weight units
    noise: nonzero-input          # explore only on steps where some thresholded sensor is on
    seed: 1
