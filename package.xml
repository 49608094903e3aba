<?xml version="1.0"?>
<!-- ROS 1 package manifest: with this folder on ROS_PACKAGE_PATH, roslaunch finds the
     launch files (launch/) and the node executable (scripts/mpf_node). The Python
     package itself is installed with pip (README: ROS 1). -->
<package format="2">
  <name>mpf_testbed</name>
  <version>0.1.0</version>
  <description>Monocular person following: the MPF pipeline as a ROS 1 node (mpf robot) and a
    MuJoCo-simulated Dingo with a RealSense as a ROS 1 robot (mpf sim-ros).</description>
  <maintainer email="mpf-testbed@users.noreply.github.com">The MPF testbed authors</maintainer>
  <license>MIT</license>

  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
</package>
