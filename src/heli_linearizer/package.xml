<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_linearizer</name>
  <version>0.1.0</version>
  <description>Linear models of the X-Cell 60 at any trim (every form of the paper), modal analysis, component derivatives, envelope sweep and exports (ROS-free), and the trim/linearize service and modal report nodes.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>heli_ros</exec_depend>
  <exec_depend>heli_dynamics</exec_depend>
  <exec_depend>heli_msgs</exec_depend>
  <exec_depend>heli_msgs_py</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-control-pip</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
