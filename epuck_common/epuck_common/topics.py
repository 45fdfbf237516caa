"""Topic and service names, relative so that a namespace (`-r __ns:=/robot1`) applies.

The names follow the e-puck drivers: `ps0`..`ps7`, `cmd_vel`, `odom`; the camera follows
the real driver and image_transport (`camera/image_raw`, `camera/camera_info`).
"""
from epuck_common.epuck import IR_NAMES

IR = {name: name for name in IR_NAMES}          # ps0 .. ps7, sensor_msgs/Range
CAMERA_IMAGE = "camera/image_raw"               # sensor_msgs/Image, rgb8
CAMERA_INFO = "camera/camera_info"              # sensor_msgs/CameraInfo
CMD_VEL = "cmd_vel"                             # geometry_msgs/Twist (or TwistStamped)
ODOM = "odom"                                   # nav_msgs/Odometry from the wheels
CLOCK = "/clock"                                # rosgraph_msgs/Clock, absolute: one clock

# Simulator ground truth and controls
SIM_GROUND_TRUTH = "sim/ground_truth"           # nav_msgs/Odometry, frame 'world'
SIM_COLLISIONS = "sim/collisions"               # std_msgs/UInt32, total so far
SIM_TARGET_DISTANCE = "sim/target_distance"     # std_msgs/Float64, m, body edge to target
SIM_TARGET_REACHED = "sim/target_reached"       # std_msgs/Bool
SIM_TOPDOWN = "sim/topdown"                     # sensor_msgs/Image, rgb8, low rate
SIM_RESET = "sim/reset"                         # std_srvs/Trigger
SIM_PAUSE = "sim/pause"                         # std_srvs/SetBool

# The controller layers' wheel-speed suggestions (sensor_msgs/JointState, see suggestion.py)
AVOID_SUGGESTION = "avoid/wheels"
SEEK_SUGGESTION = "seek/wheels"
WANDER_SUGGESTION = "wander/wheels"

# What the simulator publishes for each robot every frame (and again while it is paused), and
# once a run (/clock is absolute; the top view is in the run's namespace, not a robot's).
ROBOT_FRAME = (*IR.values(), CAMERA_IMAGE, CAMERA_INFO, ODOM, SIM_GROUND_TRUTH, SIM_COLLISIONS,
               SIM_TARGET_DISTANCE, SIM_TARGET_REACHED)
RUN = (CLOCK, SIM_TOPDOWN)
# Every topic the system publishes (besides /rosout and /parameter_events): what a recording
# of a run must hold before the run starts (a run without a wander layer has no wander/wheels).
PUBLISHED = (CLOCK, *ROBOT_FRAME, SIM_TOPDOWN, AVOID_SUGGESTION, SEEK_SUGGESTION, WANDER_SUGGESTION, CMD_VEL)
