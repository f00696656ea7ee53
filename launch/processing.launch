<launch>
  <!-- The processing nodes of the chain (part of full_chain.launch and pipeline.launch):
         imu/<segment> -> ik_node -> kinematics (+ joint_states, tf ground -> bodies)
         kinematics + insole/<side> -> id_node -> dynamics -> so_node -> muscle_states
       Their parameters come from the caller: config/pipeline.yaml, then a subject profile
       (config/subjects/*.yaml) loaded into the root namespace; the args below override some.
       dynamics:=false runs IK only (setup lower_body). Empty args keep the loaded value. -->
  <arg name="dynamics" default="true"/>
  <arg name="model" default=""/>
  <arg name="workers" default="2"/>
  <arg name="filter" default=""/>  <!-- lowpass_smooth | local_polynomial | none; empty: config -->
  <arg name="filter_window" default=""/>      <!-- samples (empty: config) -->
  <arg name="filter_delay" default=""/>       <!-- samples (empty: config) -->
  <arg name="rate" default=""/>               <!-- Hz of the sensor sets (ik_node's filter grid) -->
  <arg name="replay_rate" default="1.0"/>     <!-- rosbag play -r: ik_node's missing_timeout x it -->
  <arg name="insole_latency" default=""/>     <!-- s, id_node ~wrench_latency -->
  <arg name="tf_prefix" default=""/>
  <arg name="deadline" default=""/>           <!-- s, so_node ~deadline (0: none) -->
  <arg name="warm_start" default="per_worker"/>  <!-- so_node: per_worker | none -->
  <arg name="only_so" default="false"/>       <!-- so_node alone (a recorded dynamics stream) -->
  <arg name="wrench_source" default=""/>      <!-- id_node ~wrench_source: insoles | forceplates -->
  <arg name="grf_direction" default=""/>      <!-- id_node ~grf_direction: ground | foot -->
  <arg name="grf_shear" default=""/>          <!-- id_node ~grf_shear: estimated | none -->
  <arg name="grf_split" default=""/>          <!-- id_node ~grf_split: moment | normals -->
  <arg name="joint_reactions" default=""/>    <!-- so_node ~joint_reactions: true | false | [joints] -->
  <arg name="missing_timeout" default=""/>    <!-- s, ik_node ~missing_timeout -->
  <arg name="wrench_timeout" default=""/>     <!-- s, id_node ~wrench_timeout -->
  <!-- SCHED_FIFO priority (1-99) of every thread of ik_node, id_node and so_node once set up
       (~realtime_priority, README "Latency"); empty: normal scheduling -->
  <arg name="realtime_priority" default=""/>

  <node unless="$(arg only_so)" pkg="rtmsk" type="ik_node" name="ik_node" output="screen">
    <param if="$(eval arg('model') != '')" name="model" value="$(arg model)"/>
    <param if="$(eval arg('filter') != '')" name="filter" value="$(arg filter)"/>
    <param if="$(eval arg('filter_window') != '')" name="filter_window" value="$(arg filter_window)"/>
    <param if="$(eval arg('filter_delay') != '')" name="filter_delay" value="$(arg filter_delay)"/>
    <param if="$(eval arg('rate') != '')" name="rate" value="$(arg rate)"/>
    <param name="tf_prefix" value="$(arg tf_prefix)"/>
    <param name="replay_rate" value="$(arg replay_rate)"/>
    <param if="$(eval arg('realtime_priority') != '')" name="realtime_priority"
           value="$(arg realtime_priority)"/>
    <param if="$(eval arg('missing_timeout') != '')" name="missing_timeout"
           value="$(arg missing_timeout)"/>
  </node>
  <group if="$(arg dynamics)">
    <node unless="$(arg only_so)" pkg="rtmsk" type="id_node" name="id_node" output="screen">
      <param if="$(eval arg('model') != '')" name="model" value="$(arg model)"/>
      <param if="$(eval arg('insole_latency') != '')" name="wrench_latency"
             value="$(arg insole_latency)"/>
      <param if="$(eval arg('rate') != '')" name="kinematics_rate" value="$(arg rate)"/>
      <param if="$(eval arg('wrench_source') != '')" name="wrench_source"
             value="$(arg wrench_source)"/>
      <param if="$(eval arg('grf_direction') != '')" name="grf_direction"
             value="$(arg grf_direction)"/>
      <param if="$(eval arg('grf_shear') != '')" name="grf_shear" value="$(arg grf_shear)"/>
      <param if="$(eval arg('grf_split') != '')" name="grf_split" value="$(arg grf_split)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
      <param if="$(eval arg('wrench_timeout') != '')" name="wrench_timeout"
             value="$(arg wrench_timeout)"/>
      <param if="$(eval arg('realtime_priority') != '')" name="realtime_priority"
             value="$(arg realtime_priority)"/>
    </node>
    <node pkg="rtmsk" type="so_node" name="so_node" output="screen">
      <param if="$(eval arg('model') != '')" name="model" value="$(arg model)"/>
      <param name="workers" value="$(arg workers)"/>
      <param if="$(eval arg('deadline') != '')" name="deadline" value="$(arg deadline)"/>
      <param name="warm_start" value="$(arg warm_start)"/>
      <param if="$(eval arg('realtime_priority') != '')" name="realtime_priority"
             value="$(arg realtime_priority)"/>
      <rosparam if="$(eval arg('joint_reactions') != '')" param="joint_reactions"
                subst_value="true">$(arg joint_reactions)</rosparam>
    </node>
  </group>
</launch>
