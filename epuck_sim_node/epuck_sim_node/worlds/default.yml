# The report's arena: a flat area surrounded by walls, blocks of different colours,
# the green one the target. Coordinates in metres, arena centre at (0, 0).
arena: {width: 1.0, height: 1.0, wall_thickness: 0.02, wall_height: 0.1, wall_color: gray}
floor_color: [0.85, 0.85, 0.8]
background_color: [0.55, 0.7, 0.9]
blocks:
  - {name: green, pose: [0.30, 0.28, 0.0], size: [0.08, 0.08], color: green}
  - {name: red, pose: [-0.05, -0.05, 0.4], size: [0.08, 0.08], color: red}
  - {name: blue, pose: [-0.28, 0.25, 0.0], size: [0.1, 0.06], color: blue}
  - {name: yellow, pose: [0.28, -0.3, 0.8], size: [0.08, 0.08], color: yellow}
robot: {pose: [-0.32, -0.32, 0.0]}
target: green
reach_distance: 0.03
