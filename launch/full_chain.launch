<launch>
  <!-- Every setup of the chain from one launch file (README "Setups (full_chain.launch)"):
       roslaunch rtmsk full_chain.launch [source:=sim|hardware|bag]
                 [setup:=full_chain|lower_body|upper_body_ar]
                 [subject:=gait2392|gait2354|gait10dof18musc] [workers:=2] [rviz:=false] [sensors:=true]
                 [processing:=true] [record:=false bag:=FILE]
       source   sim: the simulators play the subject's trial (sensors_sim.launch); hardware: the
                x-IMU3 and OpenGo drivers (drivers.launch, config/hardware_lower_body.yaml);
                bag: no sensor nodes, /use_sim_time true, a `rosbag play - -clock` feeds the chain
                (./rtmsk replay does that).
       setup    full_chain: IMUs + insoles -> IK, ID, SO. lower_body: IMUs -> IK only (no
                insoles, no ID/SO). upper_body_ar: one camera, three AprilTags -> apriltag_tracker
                -> tf -> ik_node (sensors_ar.launch; profile ar_subject, default
                rajagopal_upper_body; sim: ar_video_sim renders the model; hardware: the
                webcam `device` with the intrinsics `camera_info`).
       subject  config/subjects/<subject>.yaml: model, trial, reserves, insole placement, IMUs;
                gait2392 (default): 92 muscles, SO on the moment-arm library (fitted at first use,
                cached in $ROS_HOME/rtmsk_cache); gait2354: 54 muscles, exact paths;
                gait10dof18musc: the planar 10-coordinate, 18-muscle model (another model by
                its profile alone). subject_file:= any other profile (README "Your own model").
                moment_arms:=library|exact overrides the profile's so_node ~moment_arms.
       sensors / processing: start the sensor level / the processing nodes (false on the machine
                that does not run them: the chain split over two hosts on one ROS master).
       record   each part started records its own level into `bag`: the sensor level (imu/*,
                insoles, tf, tf_static, tag_detections, diagnostics; camera/image with
                record_images) and the outputs (kinematics, dynamics, muscle_states). -->
  <arg name="source" default="sim"/>
  <arg name="setup" default="full_chain"/>
  <arg name="subject" default="gait2392"/>
  <arg name="moment_arms" default=""/>        <!-- so_node ~moment_arms; empty: the profile's -->
  <arg name="workers" default="2"/>
  <arg name="rviz" default="false"/>
  <arg name="sensors" default="true"/>
  <arg name="processing" default="true"/>
  <arg name="record" default="false"/>
  <!-- upper_body_ar: record:=true keeps the tracker's output (tf, tag_detections: ~40 kB/s);
       record_images:=true also camera/image (mono8 640x480 at 30 fps: 9.2 MB/s) so that a replay
       can run the tracker again. track_images:=true (source:=bag): apriltag_tracker on the bag's
       camera/image instead of its recorded tag poses (./rtmsk replay sets it for such a bag). -->
  <arg name="record_images" default="false"/>
  <arg name="track_images" default="false"/>
  <arg name="bag" default="$(optenv ROS_HOME /tmp)/rtmsk_full_chain.bag"/>
  <arg name="subject_file" default="$(find rtmsk)/config/subjects/$(arg subject).yaml"/>
  <arg name="config" default="$(find rtmsk)/config/pipeline.yaml"/>
  <arg name="hardware_config" default="$(find rtmsk)/config/hardware_lower_body.yaml"/>
  <arg name="filter" default=""/>  <!-- lowpass_smooth | local_polynomial | none; empty: config -->
  <!-- ik_node's filter window and delay in samples (empty: config; 100 Hz: 31 / 10 = 100 ms);
       lower delay, more noise: ik_filter:=low_delay (below) or filter:=local_polynomial with
       21 / 5 = 50 ms, 15 / 3 = 30 ms (README "Latency") -->
  <!-- ik_filter: default (config) | low_delay (config/filter_low_delay.yaml, 100 Hz sets: a local
       polynomial, window 21, delay 5 = 50 ms); filter / filter_window / filter_delay override both -->
  <arg name="ik_filter" default="default"/>
  <arg name="filter_window" default=""/>
  <arg name="filter_delay" default=""/>
  <arg name="tf_prefix" default=""/>          <!-- namespace of every frame (~tf_prefix of all nodes) -->
  <!-- SCHED_FIFO priority (1-99) of the processing nodes' threads (~realtime_priority: README
       "Latency"); empty: normal scheduling -->
  <arg name="realtime_priority" default=""/>
  <arg name="deadline" default=""/>           <!-- s, so_node ~deadline (0: none); empty: config -->
  <!-- deterministic:=true: no SO deadline and cold-started frames, so /muscle_states do not
       depend on timing or on the worker count (replays, the determinism test) -->
  <arg name="deterministic" default="false"/>
  <!-- s of ROS time id_node waits for a frame's ground reactions (~wrench_timeout; config 0.35 s).
       deterministic:=true waits 0.8 s: on a loaded machine an insole message already played can
       reach id_node after a 0.35 s timeout has expired, and the frame would depend on that. -->
  <arg name="wrench_timeout" default="$(eval '0.8' if arg('deterministic') else '')"/>
  <!-- s of data time ik_node waits for a lagging IMU (~missing_timeout). A replay waits 0.5 s
       (the config's 0.1 s live): topics of one bag reach ik_node up to ~0.1 s apart under load,
       and a set must not depend on that; a sensor silent in the bag is left out alike. -->
  <arg name="missing_timeout" default="$(eval '0.5' if arg('source') == 'bag' else '')"/>
  <!-- only_so:=true (with source:=bag): so_node alone, on the /dynamics of a replay's output -->
  <arg name="only_so" default="false"/>
  <!-- source:=bag: the rosbag play rate (./rtmsk replay sets it; ik_node's missing_timeout x it) -->
  <arg name="replay_rate" default="1.0"/>
  <!-- id_node's ground reactions (README "Ground reactions from insoles"); empty: config value -->
  <arg name="grf_direction" default=""/>       <!-- ground | foot -->
  <arg name="grf_shear" default=""/>           <!-- estimated | none -->
  <arg name="grf_split" default=""/>           <!-- moment | normals -->
  <!-- so_node ~joint_reactions (README "Joint reaction loads live"): true, false or [joint, ...] -->
  <arg name="joint_reactions" default=""/>
  <!-- sim -->
  <arg name="ximu3_config" default="$(find rtmsk)/config/pipeline_ximu3.yaml"/>
  <arg name="rate_scale" default="1.0"/>
  <arg name="sensor_rate" default="100.0"/>    <!-- Hz of the sensor sets: simulated, recorded -->
  <arg name="static" default="1.0"/>           <!-- s of calibration pose before the trial -->
  <arg name="loop" default="false"/>
  <arg name="align_to" default="1.0"/>         <!-- s: the simulators' shared epoch is rounded up to this -->
  <arg name="insole_port" default="18388"/>
  <arg name="insole_latency" default="0.1"/>   <!-- s, the simulated insole (and plate) link latency -->
  <!-- the simulated OpenGo relay's bursts (samples, up to; config/insole_sim.yaml 8) and extra
       latency per burst (s, uniform; config 0.03); empty: config. insole_burst_max:=1
       insole_latency_jitter:=0: a fixed insole_latency link (README "Latency") -->
  <arg name="insole_burst_max" default=""/>
  <arg name="insole_latency_jitter" default=""/>
  <!-- wrench_source: insoles (insole_sim / insole_driver) or forceplates (validation:
       forceplate_sim streams the trial's plates, forceplate/<n>/wrench; id_node applies them) -->
  <arg name="wrench_source" default="insoles"/>
  <arg name="insole_model" default="realistic"/>  <!-- realistic | ideal: the simulated insoles -->
  <!-- hardware -->
  <arg name="ximu3_hardware_config" default="$(find rtmsk)/config/ximu3_lower_body_wifi.yaml"/>
  <arg name="insole_hardware_port" default="8888"/>
  <!-- upper_body_ar: its subject profile, the webcam and its calibration (camera_calibration
       YAML), the rendered ground truth of source:=sim -->
  <arg name="ar_subject" default="rajagopal_upper_body"/>
  <arg name="device" default="/dev/video0"/>
  <arg name="camera_info" default="$(find rtmsk)/config/camera_info_webcam.yaml"/>
  <arg name="camera_fps" default="30.0"/>
  <arg name="truth_file" default="$(optenv ROS_HOME /tmp)/ar_upper_body_truth.sto"/>
  <!-- a YAML loaded over config/ar_upper_body_sim.yaml (e.g. a shorter motion for a test) -->
  <arg name="ar_sim_overrides" default=""/>

  <arg name="dynamics" value="$(eval arg('setup') == 'full_chain')"/>
  <arg name="ar" value="$(eval arg('setup') == 'upper_body_ar')"/>
  <arg name="sim" value="$(eval arg('source') == 'sim' and arg('sensors') and not arg('ar'))"/>
  <arg name="hardware"
       value="$(eval arg('source') == 'hardware' and arg('sensors') and not arg('ar'))"/>
  <arg name="ar_subject_file" default="$(find rtmsk)/config/subjects/$(arg ar_subject).yaml"/>
  <arg name="profile_file" value="$(eval arg('subject_file') if not arg('ar') else
       arg('ar_subject_file'))"/>
  <!-- Unknown choices stop roslaunch with an error naming them (an undefined arg). -->
  <param unless="$(eval arg('insole_model') in ['realistic', 'ideal'])"
         name="rtmsk_insole_model" value="$(arg insole_model_must_be_realistic_or_ideal)"/>
  <param unless="$(eval arg('grf_direction') in ['', 'ground', 'foot'])"
         name="rtmsk_grf_direction" value="$(arg grf_direction_must_be_ground_or_foot)"/>
  <param unless="$(eval arg('grf_shear') in ['', 'estimated', 'none'])"
         name="rtmsk_grf_shear" value="$(arg grf_shear_must_be_estimated_or_none)"/>
  <param unless="$(eval arg('grf_split') in ['', 'moment', 'normals'])"
         name="rtmsk_grf_split" value="$(arg grf_split_must_be_moment_or_normals)"/>
  <param unless="$(eval arg('setup') in ['full_chain', 'lower_body', 'upper_body_ar'])"
         name="rtmsk_setup" value="$(arg setup_must_be_full_chain_lower_body_or_upper_body_ar)"/>
  <param unless="$(eval arg('wrench_source') in ['insoles', 'forceplates'])"
         name="rtmsk_wrench_source" value="$(arg wrench_source_must_be_insoles_or_forceplates)"/>
  <param unless="$(eval arg('source') in ['sim', 'hardware', 'bag'])"
         name="rtmsk_source" value="$(arg source_must_be_sim_hardware_or_bag)"/>
  <param unless="$(eval arg('ik_filter') in ['default', 'low_delay'])"
         name="rtmsk_ik_filter" value="$(arg ik_filter_must_be_default_or_low_delay)"/>
  <param if="$(eval arg('source') == 'bag')" name="/use_sim_time" value="true"/>

  <!-- Each part's settings only where it runs: on a split chain (one master, two launches) the
       sensor host's launch must not write the processing defaults over the processing host's
       settings, nor the processing host's launch the simulators' defaults over theirs (it did:
       insole_sim's port from config/insole_sim.yaml replaced the launch's, and the insoles went
       to a port no driver read). The subject profile is loaded by both (the same values). -->
  <group if="$(arg processing)">
    <rosparam command="load" file="$(arg config)" subst_value="true"/>
    <rosparam if="$(eval float(arg('sensor_rate')) == 100.0 or arg('source') == 'hardware')"
              command="load" file="$(find rtmsk)/config/sensors_100hz.yaml"/>
    <rosparam if="$(eval arg('ik_filter') == 'low_delay')" command="load"
              file="$(find rtmsk)/config/filter_low_delay.yaml"/>
  </group>
  <rosparam if="$(arg sim)" command="load" ns="insole_sim"
            file="$(find rtmsk)/config/insole_sim.yaml"/>
  <rosparam command="load" file="$(arg profile_file)" subst_value="true"/>
  <param if="$(eval arg('moment_arms') != '' and arg('processing'))" name="so_node/moment_arms"
         value="$(arg moment_arms)"/>
  <rosparam if="$(eval arg('source') == 'hardware' and not arg('ar'))" command="load"
            file="$(arg hardware_config)"/>

  <include if="$(arg sim)" file="$(find rtmsk)/launch/sensors_sim.launch">
    <arg name="insoles" value="$(arg dynamics)"/>
    <arg name="ximu3_config" value="$(arg ximu3_config)"/>
    <arg name="insole_sim_config" value=""/>
    <arg name="align_to" value="$(arg align_to)"/>
    <arg name="rate_scale" value="$(arg rate_scale)"/>
    <arg name="static" value="$(arg static)"/>
    <arg name="sensor_rate" value="$(arg sensor_rate)"/>
    <arg name="tf_prefix" value="$(arg tf_prefix)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="insole_port" value="$(arg insole_port)"/>
    <arg name="insole_latency" value="$(arg insole_latency)"/>
    <arg name="insole_burst_max" value="$(arg insole_burst_max)"/>
    <arg name="insole_latency_jitter" value="$(arg insole_latency_jitter)"/>
    <arg name="wrench_source" value="$(arg wrench_source)"/>
    <arg name="insole_model" value="$(arg insole_model)"/>
  </include>
  <include if="$(arg hardware)" file="$(find rtmsk)/launch/drivers.launch">
    <arg name="insoles" value="$(arg dynamics)"/>
    <arg name="ximu3_config" value="$(arg ximu3_hardware_config)"/>
    <arg name="insole_port" value="$(arg insole_hardware_port)"/>
    <arg name="tf_prefix" value="$(arg tf_prefix)"/>
  </include>

  <include if="$(eval arg('ar') and arg('sensors') and (arg('source') != 'bag' or
                     arg('track_images')))" file="$(find rtmsk)/launch/sensors_ar.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="sim_overrides" value="$(arg ar_sim_overrides)"/>
    <arg name="device" value="$(arg device)"/>
    <arg name="camera_info" value="$(arg camera_info)"/>
    <arg name="truth_file" value="$(arg truth_file)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="align_to" value="$(arg align_to)"/>
    <arg name="tf_prefix" value="$(arg tf_prefix)"/>
  </include>

  <include if="$(arg processing)" file="$(find rtmsk)/launch/processing.launch">
    <arg name="dynamics" value="$(arg dynamics)"/>
    <arg name="workers" value="$(arg workers)"/>
    <arg name="filter" value="$(arg filter)"/>
    <arg name="filter_window" value="$(arg filter_window)"/>
    <arg name="filter_delay" value="$(arg filter_delay)"/>
    <arg name="tf_prefix" value="$(arg tf_prefix)"/>
    <arg name="deadline" value="$(eval '0' if arg('deterministic') else arg('deadline'))"/>
    <arg name="warm_start" value="$(eval 'none' if arg('deterministic') else 'per_worker')"/>
    <arg name="only_so" value="$(arg only_so)"/>
    <arg name="replay_rate" value="$(arg replay_rate)"/>
    <arg name="wrench_source" value="$(arg wrench_source)"/>
    <arg name="grf_direction" value="$(arg grf_direction)"/>
    <arg name="grf_shear" value="$(arg grf_shear)"/>
    <arg name="grf_split" value="$(arg grf_split)"/>
    <arg name="joint_reactions" value="$(arg joint_reactions)"/>
    <arg name="missing_timeout" value="$(arg missing_timeout)"/>
    <arg name="wrench_timeout" value="$(arg wrench_timeout)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <!-- hardware: the rate of config/hardware_lower_body.yaml; sim: the trial's, scaled -->
    <arg if="$(eval arg('source') == 'sim' and not arg('ar'))" name="rate"
         value="$(eval float(arg('sensor_rate')) * float(arg('rate_scale')))"/>
    <arg if="$(eval arg('source') == 'bag' and not arg('ar'))" name="rate"
         value="$(arg sensor_rate)"/>
    <arg if="$(arg ar)" name="rate" value="$(arg camera_fps)"/>
    <arg if="$(eval arg('source') == 'sim')" name="insole_latency" value="$(arg insole_latency)"/>
  </include>

  <include if="$(arg rviz)" file="$(find rtmsk)/launch/visualize.launch">
    <arg name="model" value="-"/>
    <arg name="tf_prefix" value="$(arg tf_prefix)"/>
  </include>

  <arg name="image_topics" value="$(eval '|/camera/image' if arg('record_images') else '')"/>
  <arg name="sensor_topics" value="-e '(/imu/.*|/insole/(left|right)(/wrench)?|/forceplate/.*|/tf|/tf_static|/tag_detections|/diagnostics|/rtmsk_sim/epoch$(arg image_topics))'"/>
  <!-- a replay that runs the tracker again also keeps its detections -->
  <arg name="retracked" value="$(eval '/tag_detections' if arg('track_images') else '')"/>
  <arg name="output_topics" value="/kinematics /dynamics /muscle_states /muscle_states_unordered /diagnostics $(arg retracked)"/>
  <!-- the sensor nodes of every setup (the AR camera side included) run here -->
  <arg name="sensor_level" value="$(eval arg('sensors') and arg('source') != 'bag')"/>
  <node if="$(eval arg('record') and arg('sensor_level') and not arg('processing'))" pkg="rosbag"
        type="record" name="sensor_record" args="-O $(arg bag) $(arg sensor_topics)"/>
  <!-- The outputs through rtmsk's bag_recorder: rosbag record's 100-message queues drop frames
       when a faster-than-real-time replay saturates the CPU (bag_recorder_node.h). -->
  <node if="$(eval arg('record') and arg('processing') and not arg('sensor_level'))" pkg="rtmsk"
        type="bag_recorder" name="output_record" args="-O $(arg bag) $(arg output_topics)"/>
  <node if="$(eval arg('record') and arg('processing') and arg('sensor_level'))" pkg="rosbag"
        type="record" name="chain_record"
        args="-O $(arg bag) $(arg output_topics) $(arg sensor_topics)"/>
</launch>
