# Parameters of the processing nodes of launch/pipeline.launch (Gait2354 walking trial).
# Relative paths are files in the reference data (RTMSK_DATA, else ../shared/data); this file is
# loaded with subst_value, so $(find rtmsk) works. The launch file's args override some of these.
ik_node:
  model: opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim
  input: imu                      # imu: sensor_msgs/Imu on imu/<segment>; tf: world -> marker/<segment>
  sensors: [pelvis, femur_r, tibia_r, calcn_r, femur_l, tibia_l, calcn_l, torso]
  # Sensor sets: every sensor's orientation slerped onto a common grid at `rate` (devices have
  # their own clocks). A set is released when every live sensor has a sample at or after the grid
  # time; a sensor lagging the newest by more than missing_timeout is not waited for and is missing.
  rate: 60.0                      # Hz, the sensors' rate (set grid and filter); the launch scales it
  missing_timeout: 0.1            # s of data time a lagging sensor is waited for (then: missing)
  max_gap: 0.1                    # s: widest pair of samples interpolated across (else: missing)
  min_sensors: 4                  # present sensors needed to solve a set (missing ones: weight 0)
  required_sensors: [pelvis]      # ... and these must be present
  silence_timeout: 1.0            # s (wall) without data from a sensor: diagnostics ERROR
  # Calibration (static default pose; ~recalibrate service restarts it)
  calibration_frames: 30          # sensor sets in the calibration window (Markley mean)
  calibration_max_deviation: 5.0  # deg: a sensor further from its window mean refuses the window
  heading_mode: align             # align: data rotated so the model faces ground +x; opensim: the
                                  # heading enters only the offsets (= IMUPlacer + IMU IK tool)
  sensor_to_opensim_rotations: [-1.5707963267948966, 0, 0]   # z-up sensor world -> y-up ground
  base_imu_label: pelvis_imu      # heading correction: pelvis x axis -> ground x
  base_heading_axis: x
  imu_placer_setup: ""            # a lab's IMUPlacer setup: overrides the three above
  imu_ik_setup: ""                # a lab's IMUInverseKinematicsTool setup: rotations, weights, accuracy
  # OpenSimRT's low-pass + spline at OpenSim's 6 Hz (the cutoff of OpenSim's ID tool): over
  # 0.3 s, 0.1 s behind (README "Force plates as the wrench source": with the plates its ID is
  # within 2 N m of OpenSim's, the local polynomial's 5 N m at the hip)
  filter: lowpass_smooth          # lowpass_smooth | local_polynomial | none
  filter_memory: 19               # samples (lowpass_smooth): 0.3 s at 60 Hz
  filter_cutoff: 6.0              # Hz (lowpass_smooth)
  filter_delay: 6                 # samples: 0.1 s at 60 Hz
  filter_window: 19               # samples (local_polynomial)
  filter_degree: 4                # (local_polynomial)
  accuracy: 1.0e-5
  publish_tf: true
  # The root body's accelerometer (sensor_msgs/Imu linear_acceleration) gives the root translation
  # accelerations (pelvis_tx/ty/tz qdd; through the same filter); samples without it: none.
  root_accelerometer: pelvis
  root_accelerometer_position: [0.0, 0.0, 0.0]   # m, the IMU on its body (body frame)
id_node:
  model: opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim
  insoles: [left, right]
  insole_left/body: calcn_l
  insole_right/body: calcn_r
  # insole centre on calcn (OpenSim body axes), as insole_sim places it (config/insole_sim.yaml)
  insole_left/translation: [0.125, -0.05, -0.005]
  insole_right/translation: [0.125, -0.05, 0.005]
  max_wrench_gap: 0.05            # s: largest gap between insole samples to interpolate over
  wrench_timeout: 0.35            # s after the kinematics stamp: solve without the wrench
  wrench_latency: 0.1             # s: insole stamps lag the sensor instant by the link latency floor
  wrench_source: insoles          # insoles | forceplates (forceplate/<n>/wrench, world frame; the bodies of ~external_loads)
  forceplate_latency: 0.0         # s: plate stamps are the sample instants
  grf_direction: ground           # ground: along ground's vertical (the paper's choice); foot: along the insole normal
  grf_shear: estimated            # estimated: total GRF from whole-body dynamics, split by the insoles; none: the insole force only
  root_translation: auto          # auto: from the stance foot when the kinematics leave the root translations at rest (IMU IK); stance: always; kinematics: never
  grf_measured_normal: false      # estimated shear: keep each insole's normal force as the vertical part
  grf_split: moment               # estimated shear: moment: shares where the whole-body COP lies between the insoles' COPs; normals: by the normal forces
  grf_cop_shift: 0.5              # 0..1 of the whole-body COP residual every COP moves by (0: the insoles' COPs)
  grf_cop_sigma: 0.03             # m, the whole-body COP's uncertainty in the moment split
  grf_ratio_sigma: 0.3            # the normal forces' ratio's uncertainty in the moment split
  grf_pivot_height: 0.2           # m above the mass centre: where the feet's reactions are first taken to point (0: the mass centre)
  insole_min_force: 20.0          # N: below, an insole carries nothing and its COP is ignored (swing)
  insole_filter: false            # low-pass of force and COP (local polynomial) with a stated delay
  insole_rate: 100.0              # Hz, the insoles' sample rate (OpenGo)
  insole_filter_window: 11        # samples
  insole_filter_delay: 3          # samples: 30 ms at 100 Hz
  latency_estimation: true        # estimate the insole link latency from the data (diagnostics)
  use_estimated_latency: false    # true: use the estimate instead of wrench_latency once it is valid
  kinematics_rate: 60.0           # Hz of /kinematics (the latency estimator's grid); the launch scales it
  latency_window: 6.0             # s of history correlated
  latency_max: 0.3                # s, the largest latency searched
so_node:
  model: opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim
  force_set_files: [$(find rtmsk)/config/gait2354_reserve_actuators.xml]
  activation_exponent: 2.0
  use_muscle_physiology: true
  workers: 2
  deadline: 0.5                   # s per frame before it is reported as missed
  joint_reactions: false          # true (every joint) or [joint, ...]: JointReaction loads on joint_reactions
  joint_reactions_on: child       # child | parent (OpenSim's apply_on_bodies)
  joint_reactions_in: ground      # ground | child | parent | <body> (OpenSim's express_in_frame)
