<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sixton_mpc</name>
  <version>0.1.0</version>
  <description>Linear MPC of the paper (eqs. 3-6) solved with GPAD (sixton_gpad), and the MPC controller node.</description>
  <maintainer email="flightstack@sixton-robotics.org">Sixton flight stack team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>sixton_core</exec_depend>
  <exec_depend>sixton_gpad</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- PyPI only (rosdep's -pip keys); the venv installs them from requirements.lock -->
  <test_depend>python3-osqp-pip</test_depend>
  <test_depend>python3-quadprog-pip</test_depend>

  <!-- the unit tests fly the law on the simulator -->
  <test_depend>sixton_sim</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
