<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>eaxle_tv</name>
  <version>0.1.0</version>
  <description>Torque vectoring of the eaxle axle: yaw-rate reference, TV controller and the allocator inverting the static mapping; node allocator.</description>
  <maintainer email="maintainers@users.noreply.eaxle.example">eaxle maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>eaxle_params</depend>
  <depend>eaxle_model</depend>
  <depend>eaxle_plant</depend>
  <depend>eaxle_runtime</depend>
  <depend>eaxle_msgs</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-scipy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
