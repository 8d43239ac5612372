<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>eaxle_analysis</name>
  <version>0.1.0</version>
  <description>Metrics, figures and reports of the eaxle axle design and its recorded runs.</description>
  <maintainer email="maintainers@users.noreply.eaxle.example">eaxle maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>eaxle_params</depend>
  <depend>eaxle_model</depend>
  <depend>eaxle_plant</depend>
  <depend>eaxle_runtime</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- rosbags and mcap (bag reading) come from pip: setup.py install_requires -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
