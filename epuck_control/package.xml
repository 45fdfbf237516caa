<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>epuck_control</name>
  <version>0.1.0</version>
  <description>The e-puck controller's logic without ROS: IR and colour preprocessing, the avoidance, seek and wander layers, the caution's sweep, the arbiter with its fusion and reflex, and the networks they load.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ann_core</exec_depend>
  <exec_depend>epuck_common</exec_depend>
  <exec_depend>safeio</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
