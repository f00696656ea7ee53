<launch>
  <!-- The simulated sensor level of one coherent trial (part of full_chain.launch and
       pipeline.launch; run it alone with a subject profile loaded):
         rtmsk_synth_imu (at launch) -> ximu3_sim -> ximu3_driver -> imu/<segment>, tf world -> imu/*
         insole_sim (force plates + IK + model)  -> insole_driver -> insole/<side>(/wrench), COP tf
       Both simulators start at a shared epoch (~align_to, /rtmsk_sim/epoch), so a trial time t has
       the same stamp on both streams. model/motion "-": the profile's ximu3_sim/synth_* and
       insole_sim/* params (config/subjects/*.yaml); relative paths are reference-data files. -->
  <arg name="model" default="-"/>
  <arg name="motion" default="-"/>
  <arg name="bodies" default="-"/>
  <arg name="insoles" default="true"/>
  <arg name="ximu3_config" default="$(find rtmsk)/config/pipeline_ximu3.yaml"/>
  <!-- loaded into insole_sim's namespace; "" when the caller loaded it (and a profile) already -->
  <arg name="insole_sim_config" default="$(find rtmsk)/config/insole_sim.yaml"/>
  <arg name="rate_scale" default="1.0"/>
  <arg name="static" default="1.0"/>           <!-- s of default pose before the trial (calibration) -->
  <arg name="align_to" default="1.0"/>
  <arg name="insole_port" default="18388"/>
  <arg name="insole_latency" default="0.1"/>
  <!-- the relay's bursts (samples, up to) and extra latency per burst (s); empty: the config's -->
  <arg name="insole_burst_max" default=""/>
  <arg name="insole_latency_jitter" default=""/>
  <!-- realistic: the OpenGo's errors (README "Moticon OpenGo insoles"); ideal: the plates' values -->
  <arg name="insole_model" default="realistic"/>
  <arg name="loop" default="false"/>           <!-- repeat the trial until stopped -->
  <arg name="tf_prefix" default=""/>           <!-- namespace of every frame (a second subject) -->
  <arg name="sensor_rate" default=""/>         <!-- Hz the IMUs stream at; empty: the trial's rate -->
  <!-- insoles: insole_sim -> insole_driver; forceplates: forceplate_sim streams the trial's
       plates (the profile's forceplate_sim/* params) as forceplate/<n>/wrench, no insoles -->
  <arg name="wrench_source" default="insoles"/>

  <arg name="rate_option"
       value="$(eval ('--rate ' + str(arg('sensor_rate'))) if str(arg('sensor_rate')) else '')"/>
  <!-- respawn: a driver that dies comes back (counted in its diagnostics: "restarts") -->
  <node pkg="rtmsk" type="ximu3_driver" name="ximu3_driver" output="screen" respawn="true"
        respawn_delay="0.5">
    <rosparam command="load" file="$(arg ximu3_config)"/>
    <param name="tf_prefix" value="$(arg tf_prefix)"/>
  </node>
  <node pkg="rtmsk" type="pipeline_ximu3_sim" name="ximu3_sim" output="screen"
        args="$(arg model) $(arg motion) $(arg static) $(arg bodies) $(arg rate_option)">
    <rosparam command="load" file="$(arg ximu3_config)"/>
    <param name="recording" value=""/>
    <param name="rate_scale" value="$(arg rate_scale)"/>
    <param name="align_to" value="$(arg align_to)"/>
    <param name="epoch_param" value="rtmsk_sim/epoch"/>  <!-- per namespace (one per subject) -->
    <param name="loop" value="$(arg loop)"/>
    <param name="loop_skip" value="$(arg static)"/>
    <rosparam>
      wait_for_subscribers: [imu/pelvis, imu/calcn_l]
    </rosparam>
  </node>

  <group if="$(eval arg('insoles') and arg('wrench_source') == 'insoles')">
    <node pkg="rtmsk" type="insole_driver" name="insole_driver" output="screen" respawn="true"
          respawn_delay="0.5">
      <param name="bind_address" value="127.0.0.1"/>
      <param name="port" value="$(arg insole_port)"/>
      <param name="tf_prefix" value="$(arg tf_prefix)"/>
    </node>
    <node pkg="rtmsk" type="insole_sim" name="insole_sim" output="screen">
      <rosparam if="$(eval arg('insole_sim_config') != '')" command="load"
                file="$(arg insole_sim_config)"/>
      <param if="$(eval arg('model') != '-')" name="model_file" value="$(arg model)"/>
      <param if="$(eval arg('motion') != '-')" name="kinematics_file" value="$(arg motion)"/>
      <param name="port" value="$(arg insole_port)"/>
      <param name="rate_scale" value="$(arg rate_scale)"/>
      <param name="latency" value="$(arg insole_latency)"/>
      <param if="$(eval arg('insole_burst_max') != '')" name="burst_max"
             value="$(arg insole_burst_max)"/>
      <param if="$(eval arg('insole_latency_jitter') != '')" name="latency_jitter"
             value="$(arg insole_latency_jitter)"/>
      <param name="insole_model" value="$(arg insole_model)"/>
      <param name="align_to" value="$(arg align_to)"/>
      <param name="epoch_param" value="rtmsk_sim/epoch"/>
      <param name="epoch_follow" value="60.0"/>  <!-- s: ximu3_sim (slower to start) leads -->
      <param name="loop" value="$(arg loop)"/>
      <param name="loops" value="1"/>
      <param name="static" value="$(arg static)"/>
      <rosparam>
        wait_for_subscribers: [insole/left, insole/right]
      </rosparam>
    </node>
  </group>
  <node if="$(eval arg('insoles') and arg('wrench_source') == 'forceplates')" pkg="rtmsk"
        type="forceplate_sim" name="forceplate_sim" output="screen">
    <param if="$(eval arg('model') != '-')" name="model_file" value="$(arg model)"/>
    <param if="$(eval arg('motion') != '-')" name="kinematics_file" value="$(arg motion)"/>
    <param name="rate_scale" value="$(arg rate_scale)"/>
    <param name="latency" value="$(arg insole_latency)"/>
    <param name="align_to" value="$(arg align_to)"/>
    <param name="epoch_param" value="rtmsk_sim/epoch"/>
    <param name="epoch_follow" value="60.0"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="loops" value="1"/>
    <param name="static" value="$(arg static)"/>
    <param name="tf_prefix" value="$(arg tf_prefix)"/>
    <rosparam>
      wait_for_subscribers: [forceplate/1/wrench]
    </rosparam>
  </node>
</launch>
