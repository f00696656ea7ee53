# Subject profile `gait10dof18musc` of launch/full_chain.launch (subject:=gait10dof18musc): the
# planar Gait10dof18musc model of opensim-models (Pipelines/Gait10dof18musc: 10 coordinates in
# the sagittal plane, 18 Millard muscles) and its walking trial (OutputReference: IK at 100 Hz,
# force plates on calcn_r / calcn_l). An example of a model other than the paper's: the chain
# needs no code for it, only this file (README "Your own model"). Relative paths are files in the
# reference data (RTMSK_DATA, else ../shared/data).
subject:
  name: gait10dof18musc
  model: &model opensim-models/Pipelines/Gait10dof18musc/OutputReference/subject01.osim
  trial: &trial opensim-models/Pipelines/Gait10dof18musc/OutputReference/IK/subject01_walk_IK.mot
  external_loads: &loads opensim-models/Pipelines/Gait10dof18musc/OutputReference/ExperimentalData/subject01_walk_grf.xml
  # One IMU per body with a coordinate of its own (the torso observes lumbar_extension).
  sensors: &sensors [pelvis, femur_r, tibia_r, calcn_r, femur_l, tibia_l, calcn_l, torso]
  # Insole centre on calcn (OpenSim body axes: x forward, y up, z right) [m].
  left_insole: &left_insole [0.125, -0.05, -0.005]
  right_insole: &right_insole [0.125, -0.05, 0.005]
  pelvis_imu: &pelvis_imu [-0.15, 0.05, 0.0]
ximu3_sim:
  synth_model: *model
  synth_motion: *trial
  synth_bodies: *sensors
  synth_pelvis_imu_position: *pelvis_imu
insole_sim:
  model_file: *model
  kinematics_file: *trial
  external_loads_file: *loads
  left_insole_offset: *left_insole
  right_insole_offset: *right_insole
forceplate_sim:   # wrench_source:=forceplates
  model_file: *model
  kinematics_file: *trial
  external_loads_file: *loads
ik_node:
  model: *model
  sensors: *sensors
  root_accelerometer_position: *pelvis_imu
id_node:
  model: *model
  external_loads: *loads
  insole_left/translation: *left_insole
  insole_right/translation: *right_insole
model_visualizer:
  model: *model
so_node:
  model: *model
  force_set_files: [$(find rtmsk)/config/gait10dof18musc_reserve_actuators.xml]
  moment_arms: exact
  moment_arm_library: ""
