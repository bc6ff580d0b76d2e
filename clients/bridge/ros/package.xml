<?xml version="1.0"?>
<package format="2">
  <name>fa_bridge</name>
  <version>0.1.0</version>
  <description>
    fa-bridge's ROS 1 node: asks fa-server for a follow-ahead goal every period (robot pose from tf, the
    person from a tracker's PoseStamped or PoseArray, the robot's /map uploaded) and hands it to move_base.
    Built with plain CMake by the followahead project (not catkin); this manifest lets roslaunch and rosrun
    find the node, its launch file, parameters and rviz configuration.
  </description>
  <!-- No maintainer address or licence has been chosen for the project yet: placeholders. -->
  <maintainer email="maintainers@followahead.invalid">followahead maintainers</maintainer>
  <license>TBD</license>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_py</exec_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
