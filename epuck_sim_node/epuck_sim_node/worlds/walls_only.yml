# An empty arena: walls only, no blocks, no target.
arena: {width: 1.0, height: 1.0, wall_thickness: 0.02, wall_height: 0.1}
robot: {pose: [0.0, 0.0, 0.3]}
