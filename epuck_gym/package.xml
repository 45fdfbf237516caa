<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>epuck_gym</name>
  <version>0.1.0</version>
  <description>Learning from experience in the e-puck simulator: the EpuckSeek-v0 Gymnasium environment, the fitness providers that evolve the controller's networks, make evolve.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ann_core</exec_depend>
  <exec_depend>epuck_common</exec_depend>
  <exec_depend>epuck_control</exec_depend>
  <exec_depend>epuck_eval</exec_depend>
  <exec_depend>epuck_sim_node</exec_depend>
  <exec_depend>safeio</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
