<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>epuck_bringup</name>
  <version>0.1.0</version>
  <description>The whole e-puck system as one command: the system table, the launcher and its monitor, launch files and parameter files, the in-process runner, several hosts, replay of a recorded run through the controller nodes.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>epuck_common</exec_depend>
  <exec_depend>epuck_control</exec_depend>
  <exec_depend>epuck_eval</exec_depend>
  <exec_depend>epuck_sim_node</exec_depend>
  <exec_depend>epuck_tools</exec_depend>
  <exec_depend>epuck_viz</exec_depend>
  <exec_depend>avoid_node</exec_depend>
  <exec_depend>seek_node</exec_depend>
  <exec_depend>wander_node</exec_depend>
  <exec_depend>arbiter_node</exec_depend>
  <exec_depend>safeio</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
