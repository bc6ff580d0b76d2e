<!-- fa_bridge on a robot: roslaunch fa_bridge fa_bridge.launch server:=http://192.168.1.10:8080
     Parameters from config/fa_bridge.yaml (or params:=your.yaml); remap the inputs to your robot's topics, e.g.
     roslaunch fa_bridge fa_bridge.launch people:=/leg_tracker/people rviz:=true -->
<launch>
  <arg name="params" default="$(find fa_bridge)/config/fa_bridge.yaml"/>
  <arg name="server" default="" doc="fa-server's URL (default: the parameter file's)"/>
  <arg name="map_id" default="" doc="the service's id for the robot's map (default: the parameter file's)"/>
  <arg name="write_token_file" default=""
       doc="a file holding the service's write token (fa-server --write-token-file): uploading /map needs it"/>
  <arg name="person_pose" default="person_pose" doc="geometry_msgs/PoseStamped: one person"/>
  <arg name="people" default="people" doc="geometry_msgs/PoseArray: several people"/>
  <arg name="map" default="map" doc="nav_msgs/OccupancyGrid (latched)"/>
  <arg name="rviz" default="false" doc="also start rviz with the bridge's view"/>
  <arg name="node_name" default="fa_bridge"/>

  <node pkg="fa_bridge" type="fa-bridge" name="$(arg node_name)" args="--adapter ros" output="screen"
        respawn="true" respawn_delay="2">
    <rosparam command="load" file="$(arg params)"/>
    <param if="$(eval server != '')" name="server" value="$(arg server)"/>
    <param if="$(eval map_id != '')" name="map_id" value="$(arg map_id)"/>
    <param if="$(eval write_token_file != '')" name="write_token_file" value="$(arg write_token_file)"/>
    <remap from="person_pose" to="$(arg person_pose)"/>
    <remap from="people" to="$(arg people)"/>
    <remap from="map" to="$(arg map)"/>
    <!-- rviz's "Publish Point" tool picks the person to follow. -->
    <remap from="~select_target_point" to="/clicked_point"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="fa_bridge_rviz"
        args="-d $(find fa_bridge)/rviz/fa_bridge.rviz"/>
</launch>
