<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>eaxle_can</name>
  <version>0.1.0</version>
  <description>CAN link of the eaxle graph: DBC, AUTOSAR E2E protection, codec, bridge node, ECU emulator, replay and export tools.</description>
  <maintainer email="maintainers@users.noreply.eaxle.example">eaxle maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>eaxle_params</depend>
  <depend>eaxle_model</depend>
  <depend>eaxle_runtime</depend>
  <depend>eaxle_analysis</depend>
  <depend>eaxle_msgs</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>can_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-can</exec_depend>
  <exec_depend>python3-cantools</exec_depend>
  <exec_depend>python3-msgpack</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>can-utils</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
