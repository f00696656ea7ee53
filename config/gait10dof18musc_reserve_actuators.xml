<?xml version="1.0" encoding="UTF-8"?>
<!-- Residual and reserve actuators for static optimization of Gait10dof18musc in the rtmsk
     chain (config/subjects/gait10dof18musc.yaml, so_node ~force_set_files), as
     config/gait2354_reserve_actuators.xml does for Gait2354: strong, unbounded pelvis residuals
     (the insoles measure no shear or free moment) and a weak (10 N m) unbounded reserve on every
     joint, so that a frame stays feasible when the 18 muscles cannot match its torque. -->
<OpenSimDocument Version="30000">
  <ForceSet name="gait10dof18musc_pipeline_reserves">
    <objects>
      <CoordinateActuator name="residual_pelvis_tilt">
        <coordinate>pelvis_tilt</coordinate>
        <optimal_force>300.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="residual_pelvis_tx">
        <coordinate>pelvis_tx</coordinate>
        <optimal_force>1000.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="residual_pelvis_ty">
        <coordinate>pelvis_ty</coordinate>
        <optimal_force>1000.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_hip_flexion_r">
        <coordinate>hip_flexion_r</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_knee_angle_r">
        <coordinate>knee_angle_r</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_ankle_angle_r">
        <coordinate>ankle_angle_r</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_hip_flexion_l">
        <coordinate>hip_flexion_l</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_knee_angle_l">
        <coordinate>knee_angle_l</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_ankle_angle_l">
        <coordinate>ankle_angle_l</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
      <CoordinateActuator name="reserve_lumbar_extension">
        <coordinate>lumbar_extension</coordinate>
        <optimal_force>10.0</optimal_force>
        <min_control>-infinity</min_control>
        <max_control>infinity</max_control>
      </CoordinateActuator>
    </objects>
    <groups />
  </ForceSet>
</OpenSimDocument>
