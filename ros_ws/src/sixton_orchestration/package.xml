<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sixton_orchestration</name>
  <version>0.1.0</version>
  <description>The orchestrator: scenarios and campaigns, each node as its own process or the nodes' objects in one, the command line.</description>
  <maintainer email="flightstack@sixton-robotics.org">Sixton flight stack team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sixton_msgs</exec_depend>
  <exec_depend>sixton_core</exec_depend>
  <exec_depend>sixton_sim</exec_depend>
  <exec_depend>sixton_mpc</exec_depend>
  <exec_depend>sixton_baseline</exec_depend>
  <exec_depend>sixton_tools</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- PyPI only (rosdep's -pip keys); the venv installs them from requirements.lock -->
  <exec_depend>python3-pyarrow-pip</exec_depend>
  <exec_depend>python3-ray-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
