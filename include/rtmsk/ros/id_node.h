// ROS node class of `id_node`: rtmsk/Kinematics + insoles (rtmsk/Insole: normal force and
// centre of pressure in the insole frame, synchronised by stamp) -> inverse dynamics ->
// rtmsk/Dynamics. The COP comes in the rtmsk/Insole message (insole frame); the insole's pose in
// ground is the foot's at the frame's own q (the model's <body>_insole frame, or params), so no
// tf is looked up (replays are bit-identical whichever tf messages have arrived). The node
// publishes <body> -> <side>_insole as a static tf for viewers. The insole wrenches are
// formed by id::InsoleLoads (~grf_direction ground|foot, ~grf_shear estimated|none); the
// insoles are optionally smoothed (filter::InsoleSmoother, ~insole_filter) and their link
// latency estimated from the data (sync::LagEstimator, ~latency_estimation). Also publishes the
// combined joint states (sensor_msgs/JointState joint_states_dynamics: q, qd and the ID
// generalized forces as effort, N m or N) and each foot's ground reaction
// (geometry_msgs/WrenchStamped grf/<side>, in the world frame (REP 103, z up), force and torque
// about world's origin [N, N m]). Every frame name carries ~tf_prefix (node_support.h
// prefixedFrame).
// Release (real-time contract): a kinematics frame leaves the wait as soon as it is complete
// (both insoles have a sample at or after its stamp + ~wrench_latency), checked on every
// kinematics and insole message; else at stamp + ~wrench_timeout by a one-shot ros::Timer on ROS
// time (sim time in replays). No polling timer: each frame is published the moment it can be
// solved. A timeout is decided in the timer's callback only, never in a data callback: the
// callback queue runs the timer after the messages that had arrived before it fired, so when the
// spinner falls behind (ROS time moves on while insole samples wait in the queue) a frame whose
// samples are already in is solved with them, not timed out.
// ~wrench_source forceplates: instead of the insoles, the trial's force plates
// (geometry_msgs/WrenchStamped forceplate/<n>/wrench, n = 1.. in the order of the ExternalForces
// of ~external_loads, in the world frame: force and torque about world's origin) are applied to
// the bodies the ExternalLoads names. ~root_translation (auto|stance|kinematics): the root's
// translation rates from the stance foot (id::RootTranslationEstimator) when the kinematics do
// not track them (auto: in every frame whose root speeds and accelerations are all zero; ik_node
// fills the accelerations from the pelvis accelerometer), always, or never.
//
// Threading: single-threaded (ros::spin in src/nodes/id_node.cpp): the kinematics, insole and
// force-plate callbacks, the timeout timer and the diagnostics timer all run on the spinner
// thread, so nothing is locked.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <rtmsk/Dynamics.h>
#include <rtmsk/Insole.h>
#include <rtmsk/Kinematics.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "rtmsk/filter/insole_smoother.h"
#include "rtmsk/id/insole_loads.h"
#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/id/root_translation.h"
#include "rtmsk/sync/delay_queue.h"
#include "rtmsk/sync/lag_estimator.h"
#include "rtmsk/sync/stamped_buffer.h"

namespace rtmsk::ros_layer {

/// One insole's pose params (~insole_<side>/body, ~insole_<side>/translation).
struct IdInsoleParams {
  std::string side;  ///< e.g. left
  std::string body;  ///< default calcn_l (left), else calcn_r
  /// m, body frame: the insole centre when the model has no <body>_insole frame (3 values)
  std::vector<double> translation{0.12, -0.02, 0.0};
  bool body_given = false, translation_given = false;  ///< set explicitly (the plates' soles)

  static IdInsoleParams load(ros::NodeHandle& pnh, const std::string& side);
};

/// id_node's parameters (private namespace); the defaults are stated here once,
/// config/pipeline.yaml shows the values the pipeline runs with.
struct IdNodeParams {
  std::string model;  ///< .osim (relative: a file in the reference data)
  std::string ground_frame = "ground", world_frame = "world";  ///< with tf_prefix
  std::string tf_prefix;                                       ///< ~tf_prefix (empty: none)
  double max_wrench_gap = 0.05;  ///< s: widest pair of samples interpolated across
  double wrench_latency = 0.0;   ///< s: insole stamps lag the kinematics of the same instant
  double wrench_timeout = 0.15;  ///< s after a frame's stamp: solved without its wrenches
  std::string grf_direction = "ground", grf_shear = "estimated";
  std::string grf_split = "moment";  ///< moment | normals (id::SplitShares)
  id::InsoleLoadOptions loads;       ///< direction, shear, split from the three above;
                                     ///< ~insole_min_force, ~grf_measured_normal, ~grf_cop_shift,
                                     ///< ~grf_cop_sigma, ~grf_ratio_sigma, ~grf_pivot_height
  std::string root_translation = "auto";  ///< auto | stance | kinematics
  std::string wrench_source = "insoles";  ///< insoles | forceplates
  std::vector<IdInsoleParams> insoles;    ///< ~insoles (e.g. [left, right]); none with plates
  std::string external_loads;             ///< forceplates: the trial's ExternalLoads (.xml)
  double forceplate_latency = 0.0;        ///< s: plate stamps are the sample instants
  /// forceplates: the left and right insole params given explicitly (the plates' sole points)
  std::vector<IdInsoleParams> soles;
  bool insole_filter = false;
  filter::InsoleSmootherOptions smoother;  ///< ~insole_rate, ~insole_filter_window, _delay
  bool latency_estimation = true, use_estimated_latency = false;
  sync::LagEstimatorOptions lag;  ///< ~kinematics_rate, ~latency_window, ~latency_max

  /// Reads every parameter; throws std::runtime_error / std::invalid_argument for missing or
  /// bad ones.
  static IdNodeParams load(ros::NodeHandle& pnh);
};

class IdNode {
 public:
  IdNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  enum class RootMode { Auto, Stance, Kinematics };

 private:
  struct Insole {
    std::string side;  // "left" / "right"
    std::string body;  // e.g. calcn_l
    int body_index = -1;
    // normal force (N), COP x, y in the insole frame (m); smoothed when ~insole_filter
    std::unique_ptr<sync::StampedBuffer<std::array<double, 3>>> samples;
    std::unique_ptr<filter::InsoleSmoother> smoother;
    ros::Subscriber sub;
    ros::Publisher grf_pub;  // grf/<side>
    SimTK::Transform X_BI;   // the insole frame on its body (the static tf published)
    uint64_t received = 0, missing = 0, rejected = 0;
  };

  /// One force plate of ~external_loads (wrench_source forceplates).
  struct Plate {
    std::string topic;  // forceplate/<n>/wrench
    std::string body;
    int body_index = -1;
    SimTK::Vec3 p_sole{0};  // sole point on the body (m, body frame)
    // force, torque about the origin, ground axes (N, N m)
    std::unique_ptr<sync::StampedBuffer<std::array<double, 6>>> samples;
    ros::Subscriber sub;
    uint64_t received = 0, missing = 0, rejected = 0;
  };
  /// The root estimator, latency estimator and the insoles or plates from params_.
  void setUpSources();
  void setUpInsoles();
  void setupPlates();
  void onPlate(size_t plate, const geometry_msgs::WrenchStamped::ConstPtr& msg);
  /// The plates at kinematics stamp t (wrenches_, contacts_); false: none has a sample.
  void readPlates(const ros::Time& t);
  /// Insole contacts (COP, normal force) of readings_ into contacts_.
  void insoleContacts();
  /// The root translation rates from contacts_ (~root_translation), into qd_, qdd_.
  void estimateRoot(const rtmsk::Kinematics& k);
  void onKinematics(const rtmsk::Kinematics::ConstPtr& msg);
  void onInsole(size_t side, const rtmsk::Insole::ConstPtr& msg);
  /// The sample into its side's buffer (through the smoother when ~insole_filter).
  void storeInsole(size_t side, const rtmsk::Insole::ConstPtr& msg);
  /// The insoles at kinematics stamp t (interpolated at t + latency); the foot poses from this
  /// frame's q (q_ set), the same q ik_node's tf carries, so that the result does not depend on
  /// which tf messages have arrived (replays are bit-identical).
  void readInsoles(const ros::Time& t);
  void updateLatencyEstimate(double t);
  /// Solves and publishes every queued frame that is complete, oldest first (with
  /// `timeouts`, also those past their timeout at ROS time now + `slack` s: onTimeout only);
  /// then re-arms the timeout timer.
  void release(bool timeouts = false, double slack = 0.0);
  void onTimeout(const ros::TimerEvent&);
  void armTimeout();
  void solve(const rtmsk::Kinematics& k, bool timed_out);
  void publishJointStates(const rtmsk::Dynamics& d);
  void publishGroundReaction(const Insole& in, const ros::Time& stamp, const id::ExternalWrench& w);
  /// The 1 Hz diagnostics timer: one update of diagnostics_ (status "<node>: inverse dynamics").
  void publishDiagnostics(const ros::TimerEvent&);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s);

  ros::NodeHandle nh_, pnh_;
  IdNodeParams params_;
  diagnostic_updater::Updater diagnostics_;
  std::shared_ptr<const model::Model> model_;
  std::unique_ptr<id::InverseDynamics> id_;
  std::vector<Insole> insoles_;
  std::unique_ptr<sync::DelayQueue<rtmsk::Kinematics>> queue_;
  std::string ground_frame_, world_frame_;  // with ~tf_prefix
  // s: insole stamps are this much later than the kinematics of the same instant (the
  // transport latency floor the insole driver's clock mapper cannot observe); the estimate
  // replaces ~wrench_latency when ~use_estimated_latency.
  double wrench_latency_ = 0.0;
  std::unique_ptr<id::InsoleLoads> loads_;
  std::vector<id::InsoleReading> readings_;
  bool use_plates_ = false;  // ~wrench_source forceplates
  std::vector<Plate> plates_;
  RootMode root_mode_ = RootMode::Auto;
  std::unique_ptr<id::RootTranslationEstimator> root_;
  std::vector<id::ContactPoint> contacts_;
  bool root_tracked_ = false;  // auto: the kinematics have shown root translation rates
  uint64_t root_estimated_ = 0;
  SimTK::State root_state_;  // the frame's pose (realized to Position) for the plates' contacts
  // Latency estimate: insoles' total normal force against the kinematics-implied vertical force.
  std::unique_ptr<sync::LagEstimator> lag_;
  std::unique_ptr<id::WholeBodyDynamics> whole_;
  sync::LagEstimate lag_estimate_;
  uint64_t lag_frames_ = 0;
  std::vector<int> coordinate_map_;  // message coordinate i -> model coordinate
  std::vector<double> q_, qd_, qdd_, tau_;
  SimTK::State state_;  // the model at q_ (foot poses of readInsoles)
  std::vector<id::ExternalWrench> wrenches_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Subscriber kin_sub_;
  ros::Publisher dyn_pub_, joint_pub_;
  ros::Timer timeout_timer_, diag_timer_;  // timeout: one-shot at the oldest frame's due time
  double timer_due_ = -1;                  // ROS time the timeout timer is armed for (-1: none)
  uint64_t frames_ = 0, timed_out_ = 0, rejected_ = 0;
};

}  // namespace rtmsk::ros_layer
