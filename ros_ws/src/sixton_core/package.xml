<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sixton_core</name>
  <version>0.1.0</version>
  <description>What every Sixton package shares: the vehicle model (constants, dynamics, eq. 3 linearisation) and its YAML, topic names and QoS, the node main and spinner, the controller node base and result type, reference shaping and the reference-shaper node.</description>
  <maintainer email="flightstack@sixton-robotics.org">Sixton flight stack team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>sixton_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>std_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
