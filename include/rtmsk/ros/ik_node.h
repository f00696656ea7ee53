// ROS node class of `ik_node`: sensor orientations (sensor_msgs/Imu topics or tf frames of AR
// markers, taken from every /tf message as it arrives) -> sensor sets on a common time grid
// (sync::SensorSetAssembler: slerp, missing sensors) -> calibration from a static pose and
// orientation tracking on the OpenSim model (ik::ImuTracker: stillness check, heading modes) ->
// real-time filter -> rtmsk/Kinematics (q, qd, qdd, missing_sensors), sensor_msgs/JointState and tf
// of every body.
//
// Threading: single-threaded (ros::spin in src/nodes/ik_node.cpp): the IMU and /tf callbacks, the
// diagnostics timer and the ~recalibrate service all run on the spinner thread, so nothing is
// locked (~input tf: tf2's TransformListener fills its buffer on its own thread; tf2_ros::Buffer
// locks itself). Per IMU sample the node does no allocation until a set is complete; publishing a
// frame allocates the ROS messages.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rtmsk/filter/realtime.h"
#include "rtmsk/id/root_accelerometer.h"
#include "rtmsk/ik/imu_tracker.h"
#include "rtmsk/model/model.h"
#include "rtmsk/sync/sensor_set_assembler.h"

namespace rtmsk::ros_layer {

/// ik_node's parameters (private namespace), defaults as documented in config/pipeline.yaml.
struct IkNodeParams {
  std::string model;          ///< .osim (relative: a file in the reference data)
  std::string input = "imu";  ///< imu | tf
  std::string world_frame = "world", ground_frame = "ground";  ///< with tf_prefix
  std::string tf_prefix;             ///< ~tf_prefix: namespace of every frame name (empty: none)
  std::string source_prefix;         ///< default imu/ (imu) or marker/ (tf)
  std::vector<std::string> sensors;  ///< segment names: topic <prefix><name>, frame <name>_imu
  // sensor sets
  double rate = 100.0;           ///< Hz: the sensors' rate = the set grid and the filter rate
  double missing_timeout = 0.1;  ///< s of data time a lagging sensor is waited for
  double max_gap = 0.1;          ///< s: widest pair of samples to interpolate between
  int min_sensors = 1;           ///< present sensors needed to solve a set
  std::vector<std::string> required_sensors;  ///< sensors that must be present (e.g. pelvis)
  double silence_timeout = 1.0;  ///< s (wall) without data from a sensor: diagnostics ERROR
  // calibration
  int calibration_frames = 10;                         ///< sets in the calibration window
  double calibration_max_deviation = 5.0;              ///< deg: stillness threshold of the window
  std::string heading_mode = "align";                  ///< align | opensim
  Eigen::Vector3d sensor_to_opensim{-M_PI / 2, 0, 0};  ///< rad, space-fixed XYZ
  std::string base_imu_label, base_heading_axis;
  std::string imu_placer_setup, imu_ik_setup;  ///< OpenSense setups (override the above)
  double accuracy = 1e-5;
  /// ~free_coordinates: non-empty = only these coordinates move, every other one stays at its
  /// default value whatever the model locks (ik::IKOptions::free_coordinates).
  std::vector<std::string> free_coordinates;
  // output
  /// lowpass_smooth | local_polynomial | none. The defaults are config/sensors_100hz.yaml's at
  /// the default 100 Hz rate (0.3 s memory / window, 0.1 s delay, 6 Hz: config/pipeline.yaml's
  /// spans); the launch files always load the YAML.
  std::string filter = "lowpass_smooth";
  int filter_window = 31, filter_degree = 4, filter_delay = 10, filter_memory = 31;
  double filter_cutoff = 6.0;  ///< Hz (lowpass_smooth)
  bool publish_tf = true;
  /// ~root_accelerometer: the sensor on the root body (e.g. pelvis) whose accelerometer gives
  /// the root translation accelerations (id::RootAccelerometer); empty: none (their rates stay 0).
  /// Samples without linear acceleration (REP 145 covariance -1) are not used.
  std::string root_accelerometer;
  std::vector<double> root_accelerometer_position{0, 0, 0};  ///< m, on its body (body frame)

  /// Reads every parameter; throws std::runtime_error for missing / bad ones.
  static IkNodeParams load(ros::NodeHandle& pnh);
};

class IkNode {
 public:
  IkNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  struct Sensor {
    std::string name;          // e.g. "pelvis" (topic imu/pelvis or tf frame imu/pelvis)
    std::string frame;         // model IMU frame, e.g. "pelvis_imu"
    std::string source_frame;  // tf mode: frame looked up in world_frame
    ros::Subscriber sub;
    ros::Time last_arrival;  // wall time of the last valid sample (diagnostics)
  };
  /// Missing-sensor mask of a set, kept until the filter releases the frame of that stamp.
  struct SetRecord {
    double stamp = -1;
    std::vector<std::uint8_t> missing;
  };

  void setUp();
  void onImu(size_t index, const sensor_msgs::Imu::ConstPtr& msg);
  /// tf input: every world -> <source_prefix><sensor> transform of a /tf message is a sample
  /// (none is lost between polls); other parents are looked up in the tf buffer at its stamp.
  void onTf(const tf2_msgs::TFMessage::ConstPtr& msg);
  /// Releases every complete set (gather) and processes it; t_in = wall time of the sample that
  /// completed it (event ik_in).
  void gather(const ros::Time& t_in);
  /// Calibration or tracking of one set.
  void processSet(const sync::SensorSet& set, const ros::Time& t_in);
  void onCalibrationStep(ik::TrackStep step);
  bool onRecalibrate(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void publish(const ros::Time& stamp, const std::vector<double>& q, const std::vector<double>& qd,
               const std::vector<double>& qdd, double delay, const ros::Time& t_in);
  /// The 1 Hz diagnostics timer: one update of diagnostics_ (status "<node>: inverse kinematics").
  void publishDiagnostics(const ros::TimerEvent&);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s);
  std::vector<std::string> missingAt(double stamp) const;

  ros::NodeHandle nh_, pnh_;
  IkNodeParams params_;
  diagnostic_updater::Updater diagnostics_;
  std::shared_ptr<const model::Model> model_;
  std::vector<Sensor> sensors_;
  std::unique_ptr<sync::SensorSetAssembler> assembler_;
  sync::SensorSet set_;
  std::unique_ptr<ik::ImuTracker> tracker_;
  std::vector<SetRecord> records_;  // ring, indexed by set count
  uint64_t set_count_ = 0;
  std::unique_ptr<filter::WindowedKernelFilter> filter_;
  /// The kinematics filter's kind and parameters for `channels` channels (null: ~filter none).
  std::unique_ptr<filter::WindowedKernelFilter> makeFilter(int channels) const;
  int accel_sensor_ = -1;  // index into sensors_ of ~root_accelerometer
  std::unique_ptr<id::RootAccelerometer> accel_;
  std::vector<double> zeros_, fq_, fqd_, fqdd_;
  std::vector<std::string> names_;
  ros::Publisher kin_pub_, joint_pub_;
  ros::ServiceServer recalibrate_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber tf_sub_;
  ros::Timer diag_timer_;
  SimTK::State state_;
  // counters for diagnostics
  uint64_t frames_ = 0, converged_ = 0, degraded_ = 0, rejected_ = 0, unusable_ = 0;
  uint64_t with_missing_ = 0;
  double last_solve_ms_ = 0, max_solve_ms_ = 0;
  std::string last_missing_;  // names missing from the last processed set
  bool last_usable_ = true;   // the last set had the minimum sensors
};

}  // namespace rtmsk::ros_layer
