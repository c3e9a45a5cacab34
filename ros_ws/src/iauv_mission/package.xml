<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>iauv_mission</name>
  <version>0.2.0</version>
  <description>The dynamic-grasp mission of the I-AUV: the phase machine (paper, "Task description"), the
    sequencer node that runs it and aggregates the stack's readiness, and the mission report (metrics and
    the paper's figures from a bag).</description>
  <maintainer email="maintainers@iauv-stack.org">I-AUV stack maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>iauv_common</exec_depend>
  <exec_depend>iauv_control</exec_depend>
  <exec_depend>iauv_perception</exec_depend>
  <exec_depend>iauv_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>pinocchio</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
