<!-- The simulator as a ROS robot (mpf sim-ros) and the MPF node following in it:
     roslaunch mpf_testbed sim_robot.launch [scenario:=default] [seconds:=S] [out:=DIR]
     The launch ends when the simulation does (the sim node is required). -->
<launch>
  <arg name="scenario" default="default" doc="built-in scenario name or a YAML file"/>
  <arg name="seed" default="0"/>
  <arg name="seconds" default="" doc="sim seconds (empty: the scenario's duration)"/>
  <arg name="out" default="" doc="folder of sim-ros's metrics.json, commands.csv, ... (empty: none)"/>
  <arg name="stats" default="" doc="the robot node's stats JSON (empty: none)"/>
  <arg name="params" default="{detections_topic: /mpf/detections}"
       doc="robot node fields (~config); default: the simulator's oracle detections"/>

  <!-- Before any node starts: rospy reads /use_sim_time at init (sim-ros sets it too). -->
  <param name="/use_sim_time" value="true"/>
  <node pkg="mpf_testbed" type="mpf_node" name="mpf_sim" output="screen" required="true"
        args="$(eval 'sim-ros ' + arg('scenario') + ' --seed ' + str(arg('seed')) + ' --wait-for-robot 120 --quiet'
                     + (' --seconds ' + str(arg('seconds')) if arg('seconds') else '')
                     + (' --out ' + arg('out') + ' --overwrite' if arg('out') else ''))"/>
  <include file="$(find mpf_testbed)/launch/mpf_robot.launch">
    <arg name="params" value="$(arg params)"/>
    <arg name="stats" value="$(arg stats)"/>
  </include>
</launch>
