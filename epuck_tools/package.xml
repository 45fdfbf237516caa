<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>epuck_tools</name>
  <version>0.1.0</version>
  <description>Tools around a run of the e-puck system: rosbag2 reading and writing, recording, a recorded run as frames, the topic tap, the ROS graph inspection.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>epuck_common</exec_depend>
  <exec_depend>safeio</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
