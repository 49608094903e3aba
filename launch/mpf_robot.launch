<!-- The MPF pipeline as a ROS 1 node: roslaunch mpf_testbed mpf_robot.launch [ARG:=VALUE ...]
     Topic names are relative (camera/color/image_raw, cmd_vel, ...), so ns and the
     remaps below move them; params is a dict of RobotNodeConfig fields loaded as
     ~config, overriding the config file's. -->
<launch>
  <arg name="ns" default="/" doc="namespace of the node and its relative topics"/>
  <arg name="name" default="mpf_robot" doc="node name"/>
  <arg name="config" default="$(find mpf_testbed)/experiments/configs/robot.yaml"
       doc="robot node YAML (RobotNodeConfig fields)"/>
  <arg name="params" default="{}" doc="RobotNodeConfig fields as a YAML dict, e.g. {detections_topic: /mpf/detections}"/>
  <arg name="pipeline" default="" doc="pipeline variant overriding the config's (empty: the config's)"/>
  <arg name="stats" default="" doc="JSON file of frames, ms/frame and latencies written at exit (empty: none)"/>
  <arg name="image" default="camera/color/image_raw" doc="remap of the image topic"/>
  <arg name="camera_info" default="camera/color/camera_info" doc="remap of the camera_info topic"/>
  <arg name="odometry" default="odometry/filtered" doc="remap of the odometry topic"/>
  <arg name="cmd_vel" default="cmd_vel" doc="remap of the base command topic"/>
  <arg name="required" default="false" doc="end the launch when the node exits"/>

  <group ns="$(arg ns)">
    <node pkg="mpf_testbed" type="mpf_node" name="$(arg name)" output="screen" required="$(arg required)"
          args="$(eval 'robot --config ' + arg('config')
                       + (' --pipeline ' + arg('pipeline') if arg('pipeline') else '')
                       + (' --stats ' + arg('stats') if arg('stats') else ''))">
      <rosparam param="config" subst_value="true">$(arg params)</rosparam>
      <remap from="camera/color/image_raw" to="$(arg image)"/>
      <remap from="camera/color/camera_info" to="$(arg camera_info)"/>
      <remap from="odometry/filtered" to="$(arg odometry)"/>
      <remap from="cmd_vel" to="$(arg cmd_vel)"/>
    </node>
  </group>
</launch>
