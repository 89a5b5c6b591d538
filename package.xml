<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hydraulic_loading</name>
  <version>0.1.0</version>
  <description>Servo-hydraulic structural / fatigue loading rig with compliance control: bench simulator,
    RBF state observer, adaptive backstepping position control, impedance force control with online
    environment estimation, bag recording and analysis.</description>
  <maintainer email="dev@hydraulic-loading.local">hydraulic_loading developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- the mcap Python library has no key of its own in rosdistro; mcap-ros2-support (a pip key) requires it -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- rainflow counting (ASTM E1049): a pip key of our own, config/rosdep/hydraulic_loading.yaml (docs/recording.md) -->
  <exec_depend>python3-rainflow-pip</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-xdist</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
