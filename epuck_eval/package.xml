<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>epuck_eval</name>
  <version>0.1.0</version>
  <description>Measuring e-puck controllers without ROS: the fast path, world families, shortest paths and SPL, evaluation over many worlds, two runs compared episode by episode, run figures.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ann_core</exec_depend>
  <exec_depend>epuck_common</exec_depend>
  <exec_depend>epuck_control</exec_depend>
  <exec_depend>epuck_sim_node</exec_depend>
  <exec_depend>safeio</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
