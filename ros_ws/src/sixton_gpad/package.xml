<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sixton_gpad</name>
  <version>0.1.0</version>
  <description>GPAD, the QP solver of the Sixton MPC (accelerated dual gradient projection, Patrinos and Bemporad 2014): a C99 core without allocation, in double and float, its Python binding, C test and bench.</description>
  <maintainer email="flightstack@sixton-robotics.org">Sixton flight stack team</maintainer>
  <license>Apache-2.0</license>

  <build_depend>python3-numpy</build_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <!-- PyPI only (rosdep's -pip key); the venv installs it from requirements.lock: the tests' exact reference -->
  <test_depend>python3-quadprog-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
