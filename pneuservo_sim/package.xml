<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pneuservo_sim</name>
  <version>0.1.0</version>
  <description>Nonlinear model of a double-acting pneumatic servo cylinder (chamber pressures, valve flow, load, friction, end stops), its linearisation and uncertainty sets. Pure Python: no rclpy.</description>
  <maintainer email="dev@pneuservo.invalid">pneuservo developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- python-control and slycot have no rosdep keys; requirements.txt pins them -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
