<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>heli_gym</name>
  <version>0.1.0</version>
  <description>Gymnasium environments of the X-Cell 60 model (ROS-free): hold a point, fly setpoint steps; one vehicle or a batch stepped in one compiled loop.</description>
  <maintainer email="heli@example.com">heli suite team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>heli_control</exec_depend>
  <exec_depend>heli_dynamics</exec_depend>
  <exec_depend>heli_linearizer</exec_depend>
  <exec_depend>heli_navigation</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-gymnasium-pip</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-pymap3d</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
