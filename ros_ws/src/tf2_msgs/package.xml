<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tf2_msgs</name>
  <version>0.36.0</version>
  <description>The standard TFMessage of ROS 2 (tf2_msgs/msg/TFMessage: geometry_msgs/TransformStamped[]
    transforms), built in this workspace because no PyPI wheel ships tf2_msgs; the message definition is
    the standard one, so /tf and /tf_static are what every ROS tool expects.</description>
  <maintainer email="maintainers@iauv-stack.org">I-AUV stack maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
