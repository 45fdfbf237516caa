<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>safeio</name>
  <version>0.1.0</version>
  <description>Safe file handling for every epuck-ann package: YAML with line numbers (yaml.safe_load only), typed field readers, the one bad-input error, atomic writes. No ROS.</description>
  <maintainer email="maintainers@epuck-ann.example.org">epuck-ann maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
