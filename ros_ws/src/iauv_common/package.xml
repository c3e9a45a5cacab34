<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>iauv_common</name>
  <version>0.2.0</version>
  <description>What every package of the I-AUV stack shares, as nav2_util does for nav2: the names of the
    simulator-stack contract, geometry and geodesy, the robot model on robot_description, configuration
    loading and validation, and the ROS plumbing (QoS, parameters, conversions, the ticked-node base,
    a lean executor and a node container).</description>
  <maintainer email="maintainers@iauv-stack.org">I-AUV stack maintainers</maintainer>
  <license>Apache-2.0</license>

  <build_depend>rcl</build_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl</exec_depend>
  <exec_depend>iauv_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pydantic</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
