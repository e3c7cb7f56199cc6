<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_msgs_py</name>
  <version>0.1.0</version>
  <description>Python side of the heli_msgs interfaces: numpy conversions of messages, flight-condition fields, NED/FRD to ENU/FLU frame conversions (REP 103, REP 145); no rclpy.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
