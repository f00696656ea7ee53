<launch>
  <!-- The whole rtmsk chain on one coherent trial (Gait2354 walking, subject01_walk1), no hardware:
         rtmsk_synth_imu (at launch) -> ximu3_sim -> ximu3_driver -> imu/<segment>
         insole_sim (force plates + IK + model)  -> insole_driver -> insole/<side>/wrench + COP tf
         ik_node -> kinematics -> id_node -> dynamics -> so_node -> muscle_states
       Both simulators start at a shared epoch (~align_to), so a trial time t has the same stamp on
       both streams. Relative paths are files in the reference data (RTMSK_DATA or ../shared/data).
       The same parts as full_chain.launch source:=sim subject:=gait2354 (sensors_sim.launch,
       processing.launch), with the model and trial as args.
       roslaunch rtmsk pipeline.launch [workers:=4] [filter:=local_polynomial] [record:=true bag:=/tmp/x.bag] -->
  <arg name="model" default="opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim"/>
  <arg name="motion" default="opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_walk1_ik.mot"/>
  <arg name="config" default="$(find rtmsk)/config/pipeline.yaml"/>
  <arg name="subject_file" default="$(find rtmsk)/config/subjects/gait2354.yaml"/>
  <arg name="ximu3_config" default="$(find rtmsk)/config/pipeline_ximu3.yaml"/>
  <arg name="insole_sim_config" default="$(find rtmsk)/config/insole_sim.yaml"/>
  <arg name="workers" default="2"/>
  <arg name="filter" default=""/>  <!-- lowpass_smooth | local_polynomial | none; empty: config -->
  <arg name="rate_scale" default="1.0"/>
  <arg name="static" default="1.0"/>           <!-- s of default pose before the trial (calibration) -->
  <arg name="sensor_rate" default="60.0"/>     <!-- Hz of the trial's kinematics (subject01_walk1_ik.mot) -->
  <arg name="align_to" default="1.0"/>
  <arg name="insole_port" default="18388"/>
  <arg name="insole_latency" default="0.1"/>
  <arg name="insole_model" default="realistic"/>  <!-- realistic | ideal: the simulated insoles -->
  <arg name="record" default="false"/>
  <arg name="bag" default="$(optenv ROS_HOME /tmp)/rtmsk_pipeline.bag"/>
  <arg name="bodies" default="pelvis,femur_r,tibia_r,calcn_r,femur_l,tibia_l,calcn_l,torso"/>

  <rosparam command="load" file="$(arg config)" subst_value="true"/>
  <rosparam command="load" ns="insole_sim" file="$(arg insole_sim_config)"/>
  <rosparam command="load" file="$(arg subject_file)" subst_value="true"/>

  <include file="$(find rtmsk)/launch/sensors_sim.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="motion" value="$(arg motion)"/>
    <arg name="bodies" value="$(arg bodies)"/>
    <arg name="ximu3_config" value="$(arg ximu3_config)"/>
    <arg name="insole_sim_config" value=""/>
    <arg name="rate_scale" value="$(arg rate_scale)"/>
    <arg name="static" value="$(arg static)"/>
    <arg name="align_to" value="$(arg align_to)"/>
    <arg name="insole_port" value="$(arg insole_port)"/>
    <arg name="insole_latency" value="$(arg insole_latency)"/>
    <arg name="insole_model" value="$(arg insole_model)"/>
  </include>
  <include file="$(find rtmsk)/launch/processing.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="workers" value="$(arg workers)"/>
    <arg name="filter" value="$(arg filter)"/>
    <arg name="rate" value="$(eval float(arg('sensor_rate')) * float(arg('rate_scale')))"/>
    <arg name="insole_latency" value="$(arg insole_latency)"/>
  </include>

  <node if="$(arg record)" pkg="rosbag" type="record" name="pipeline_record"
        args="-O $(arg bag) /kinematics /dynamics /muscle_states /insole/left/wrench /insole/right/wrench /imu/pelvis /diagnostics"/>
</launch>
