<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tf2_msgs</name>
  <version>0.36.4</version>
  <description>Stand-in for ROS 2 Jazzy's tf2_msgs on machines whose ROS 2 comes from the Python package index, which lacks it: TFMessage only, with Jazzy's definition (the same RIHS01 type hash). scripts/setup builds it only when tf2_msgs cannot be imported; a full ROS 2 install uses its own.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
