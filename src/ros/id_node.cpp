#include "rtmsk/ros/id_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <rtmsk/Dynamics.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <limits>
#include <utility>

#include "rtmsk/io/data_path.h"
#include "rtmsk/io/external_loads.h"
#include "rtmsk/ros/events.h"
#include "rtmsk/ros/node_support.h"
#include "rtmsk/ros/queues.h"
#include "rtmsk/ros/simtk_conversions.h"

namespace rtmsk::ros_layer {

namespace {

// The insole frame (REP 103: x forward, y left, z up into the foot) in an OpenSim-style frame
// (x forward, y up, z to the subject's right, on both legs): y_insole = -z, z_insole = y.
const SimTK::Rotation R_OpenSimInsole(SimTK::Mat33(1, 0, 0,  //
                                                   0, 0, 1,  //
                                                   0, -1, 0),
                                      true);

// world (REP 103, z up) <- ground (y up): +90 deg about x, as ik_node's world -> ground tf.
const SimTK::Rotation R_WG(SimTK::Pi / 2, SimTK::XAxis);

IdNode::RootMode parseRootMode(const std::string& text) {
  if (text == "auto") return IdNode::RootMode::Auto;
  if (text == "stance") return IdNode::RootMode::Stance;
  if (text == "kinematics") return IdNode::RootMode::Kinematics;
  throw std::invalid_argument("id_node: ~root_translation '" + text +
                              "': expected auto, stance or kinematics");
}

}  // namespace

IdInsoleParams IdInsoleParams::load(ros::NodeHandle& pnh, const std::string& side) {
  IdInsoleParams p;
  p.side = side;
  const std::string prefix = "insole_" + side + "/";
  p.body = side == "left" ? "calcn_l" : "calcn_r";
  p.body_given = pnh.getParam(prefix + "body", p.body);
  p.translation_given = pnh.getParam(prefix + "translation", p.translation);
  return p;
}

IdNodeParams IdNodeParams::load(ros::NodeHandle& pnh) {
  IdNodeParams p;
  if (!pnh.getParam("model", p.model)) throw std::runtime_error("id_node: ~model is required");
  pnh.param("ground_frame", p.ground_frame, p.ground_frame);
  pnh.param("world_frame", p.world_frame, p.world_frame);
  p.tf_prefix = tfPrefixParam(pnh);
  pnh.param("max_wrench_gap", p.max_wrench_gap, p.max_wrench_gap);
  pnh.param("wrench_latency", p.wrench_latency, p.wrench_latency);
  pnh.param("wrench_timeout", p.wrench_timeout, p.wrench_timeout);
  pnh.param("grf_direction", p.grf_direction, p.grf_direction);
  pnh.param("grf_shear", p.grf_shear, p.grf_shear);
  p.loads.direction = id::parseGrfDirection(p.grf_direction);
  p.loads.shear = id::parseGrfShear(p.grf_shear);
  pnh.param("insole_min_force", p.loads.min_force, p.loads.min_force);
  p.loads.split.min_normal_force = p.loads.min_force;
  pnh.param("grf_measured_normal", p.loads.split.measured_normal, false);
  pnh.param("grf_split", p.grf_split, p.grf_split);
  p.loads.split.shares = id::parseGrfSplit(p.grf_split);
  id::SplitOptions& split = p.loads.split;
  pnh.param("grf_cop_shift", split.cop_shift, split.cop_shift);
  pnh.param("grf_cop_sigma", split.cop_sigma, split.cop_sigma);
  pnh.param("grf_ratio_sigma", split.ratio_sigma, split.ratio_sigma);
  pnh.param("grf_pivot_height", split.pivot_height, split.pivot_height);
  if (!(split.cop_shift >= 0 && split.cop_shift <= 1) || !(split.cop_sigma > 0) ||
      !(split.ratio_sigma > 0))
    throw std::invalid_argument(
        "id_node: ~grf_cop_shift must lie in [0, 1], ~grf_cop_sigma and ~grf_ratio_sigma > 0");
  pnh.param("root_translation", p.root_translation, p.root_translation);
  pnh.param("wrench_source", p.wrench_source, p.wrench_source);
  if (p.wrench_source != "insoles" && p.wrench_source != "forceplates")
    throw std::invalid_argument("id_node: ~wrench_source '" + p.wrench_source +
                                "': expected insoles or forceplates");
  if (p.wrench_source == "forceplates") {
    if (!pnh.getParam("external_loads", p.external_loads))
      throw std::runtime_error("id_node: ~wrench_source forceplates needs ~external_loads");
    pnh.param("forceplate_latency", p.forceplate_latency, p.forceplate_latency);
    for (const char* side : {"left", "right"}) {
      IdInsoleParams sole = IdInsoleParams::load(pnh, side);
      if (sole.body_given && sole.translation_given && sole.translation.size() == 3)
        p.soles.push_back(sole);
    }
  } else {
    std::vector<std::string> sides;  // e.g. [left, right]; empty: ID without external loads
    pnh.getParam("insoles", sides);
    for (const auto& side : sides) p.insoles.push_back(IdInsoleParams::load(pnh, side));
  }
  pnh.param("insole_filter", p.insole_filter, p.insole_filter);
  pnh.param("insole_rate", p.smoother.rate_hz, p.smoother.rate_hz);
  pnh.param("insole_filter_window", p.smoother.window, p.smoother.window);
  pnh.param("insole_filter_delay", p.smoother.delay, p.smoother.delay);
  p.smoother.min_force = p.loads.min_force;
  pnh.param("latency_estimation", p.latency_estimation, p.latency_estimation);
  pnh.param("use_estimated_latency", p.use_estimated_latency, p.use_estimated_latency);
  pnh.param("kinematics_rate", p.lag.rate_hz, p.lag.rate_hz);
  pnh.param("latency_window", p.lag.window_s, p.lag.window_s);
  pnh.param("latency_max", p.lag.max_lag_s, p.lag.max_lag_s);
  return p;
}

IdNode::IdNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), params_(IdNodeParams::load(pnh_)), diagnostics_(nh_, pnh_) {
  const IdNodeParams& p = params_;
  model_ = model::Model::load(dataPathParam(p.model));
  root_state_ = model_->defaultState();
  id_ = std::make_unique<id::InverseDynamics>(model_);
  ground_frame_ = prefixedFrame(p.tf_prefix, p.ground_frame);
  world_frame_ = prefixedFrame(p.tf_prefix, p.world_frame);
  wrench_latency_ = p.wrench_latency;
  loads_ = std::make_unique<id::InsoleLoads>(model_, p.loads);
  queue_ = std::make_unique<sync::DelayQueue<rtmsk::Kinematics>>(256, p.wrench_timeout);
  setUpSources();
  const size_t n = model_->coordinates().size();
  q_.assign(n, 0);
  qd_.assign(n, 0);
  qdd_.assign(n, 0);
  tau_.assign(n, 0);
  state_ = model_->defaultState();
  // TCP_NODELAY on every input: without it Nagle's algorithm and delayed ACKs hold small
  // messages back by up to ~40 ms (the "hidden queue" between nodes, issue 11).
  kin_sub_ = nh_.subscribe("kinematics", kFrameQueue, &IdNode::onKinematics, this,
                           ros::TransportHints().tcpNoDelay());
  dyn_pub_ = nh_.advertise<rtmsk::Dynamics>("dynamics", 1000);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states_dynamics", 100);
  // The timeout timer: one-shot, ROS time, armed by release() for the oldest frame's due time.
  timeout_timer_ =
      nh_.createTimer(ros::Duration(p.wrench_timeout), &IdNode::onTimeout, this, true, false);
  diagnostics_.setHardwareID(model_->name());
  diagnostics_.add("inverse dynamics", this, &IdNode::diagnose);
  diag_timer_ = nh_.createTimer(ros::Duration(1.0), &IdNode::publishDiagnostics, this);
  ROS_INFO(
      "id_node: model %s, %zu insoles (grf %s, shear %s, filter %s), %zu force plates, root "
      "translation %s, waiting up to %.0f ms",
      model_->name().c_str(), insoles_.size(), p.grf_direction.c_str(), p.grf_shear.c_str(),
      p.insole_filter ? "on" : "off", plates_.size(), p.root_translation.c_str(),
      p.wrench_timeout * 1e3);
}

void IdNode::setUpSources() {
  const IdNodeParams& p = params_;
  root_mode_ = parseRootMode(p.root_translation);
  if (root_mode_ != RootMode::Kinematics) {
    id::RootTranslationOptions ro;
    ro.min_weight = p.loads.min_force;
    root_ = std::make_unique<id::RootTranslationEstimator>(model_, ro);
  }
  use_plates_ = p.wrench_source == "forceplates";
  if (p.latency_estimation) {
    lag_ = std::make_unique<sync::LagEstimator>(p.lag);
    whole_ = std::make_unique<id::WholeBodyDynamics>(model_);
  }
  if (use_plates_)
    setupPlates();
  else
    setUpInsoles();
  readings_.resize(insoles_.size());
}

void IdNode::setUpInsoles() {
  for (const IdInsoleParams& ip : params_.insoles) {
    Insole in;
    in.side = ip.side;
    in.body = ip.body;
    in.body_index = model_->findBody(in.body);
    if (in.body_index < 0)
      throw std::runtime_error("id_node: no body '" + in.body + "' in the model");
    // Pose of the insole on its body: the model's <body>_insole frame if it has one, else params.
    SimTK::Transform X_BF;
    const int frame = model_->findFrame(in.body + "_insole");
    if (frame >= 0) {
      X_BF = model_->frames()[frame].X_BF;
    } else {
      const std::vector<double>& xyz = ip.translation;
      if (xyz.size() != 3)
        throw std::runtime_error("id_node: insole_" + ip.side + "/translation needs 3 values");
      X_BF = SimTK::Transform(SimTK::Vec3(xyz[0], xyz[1], xyz[2]));
    }
    in.X_BI = SimTK::Transform(X_BF.R() * R_OpenSimInsole, X_BF.p());
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = prefixedFrame(params_.tf_prefix, in.body);
    t.child_frame_id = prefixedFrame(params_.tf_prefix, ip.side + "_insole");
    t.transform = toTransformMsg(in.X_BI);
    static_tf_.sendTransform(t);
    sync::StampedBufferOptions o;
    o.capacity = 512;
    o.max_age = 5.0;
    in.samples = std::make_unique<sync::StampedBuffer<std::array<double, 3>>>(o);
    if (params_.insole_filter)
      in.smoother = std::make_unique<filter::InsoleSmoother>(params_.smoother);
    in.grf_pub = nh_.advertise<geometry_msgs::WrenchStamped>("grf/" + ip.side, 100);
    insoles_.push_back(std::move(in));
  }
  for (size_t i = 0; i < insoles_.size(); ++i) {
    boost::function<void(const rtmsk::Insole::ConstPtr&)> cb =
        [this, i](const rtmsk::Insole::ConstPtr& m) { onInsole(i, m); };
    insoles_[i].sub =
        nh_.subscribe<rtmsk::Insole>("insole/" + insoles_[i].side, kSensorQueue, cb,
                                     ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
}

void IdNode::setupPlates() {
  const io::ExternalLoadsSpec spec = io::readExternalLoads(dataPathParam(params_.external_loads));
  for (const io::ExternalForceSpec& f : spec.forces) {
    if (!f.applies_force) continue;
    Plate p;
    p.topic = "forceplate/" + std::to_string(plates_.size() + 1) + "/wrench";
    p.body = f.applied_to_body;
    p.body_index = model_->findBody(p.body);
    if (p.body_index <= 0)
      throw std::runtime_error("id_node: " + spec.path + ": ExternalForce " + f.name +
                               " is applied to '" + p.body + "', not a body of the model");
    sync::StampedBufferOptions o;
    o.capacity = 2048;
    o.max_age = 5.0;
    p.samples = std::make_unique<sync::StampedBuffer<std::array<double, 6>>>(o);
    // The sole point of the foot (the insole centre of the side on this body, if configured):
    // the root estimate's contact point is where the plate's line of action passes it closest.
    for (const IdInsoleParams& sole : params_.soles) {
      if (sole.body == p.body) {
        const std::vector<double>& xyz = sole.translation;
        p.p_sole = SimTK::Vec3(xyz[0], xyz[1], xyz[2]);
      }
    }
    plates_.push_back(std::move(p));
  }
  if (plates_.empty()) throw std::runtime_error("id_node: " + spec.path + " applies no force");
  for (size_t i = 0; i < plates_.size(); ++i) {
    boost::function<void(const geometry_msgs::WrenchStamped::ConstPtr&)> cb =
        [this, i](const geometry_msgs::WrenchStamped::ConstPtr& m) { onPlate(i, m); };
    plates_[i].sub = nh_.subscribe<geometry_msgs::WrenchStamped>(
        plates_[i].topic, kSensorQueue, cb, ros::VoidConstPtr(),
        ros::TransportHints().tcpNoDelay());
  }
}

void IdNode::onInsole(size_t side, const rtmsk::Insole::ConstPtr& msg) {
  storeInsole(side, msg);
  release();  // this sample may complete the oldest frames
}

void IdNode::storeInsole(size_t side, const rtmsk::Insole::ConstPtr& msg) {
  Insole& in = insoles_[side];
  ++in.received;
  const double t = msg->header.stamp.toSec(), force = msg->total_force;
  // An unloaded insole has no COP (NaN): the smoother holds the last loaded one.
  Eigen::Vector2d cop(msg->cop.x, msg->cop.y);
  if (!cop.allFinite()) cop.setZero();
  if (!std::isfinite(force)) {
    ++in.rejected;
    return;
  }
  if (!in.smoother) {
    in.samples->insert(t, {force, cop.x(), cop.y()});
    return;
  }
  if (in.smoother->push(t, force, cop) != filter::FilterStatus::kOk) return;
  const filter::InsoleSample& o = in.smoother->output();
  if (o.valid) in.samples->insert(o.t, {o.force, o.cop.x(), o.cop.y()});
}

void IdNode::onPlate(size_t plate, const geometry_msgs::WrenchStamped::ConstPtr& msg) {
  Plate& p = plates_[plate];
  ++p.received;
  const auto& f = msg->wrench.force;
  const auto& m = msg->wrench.torque;
  const SimTK::Vec3 F = ~R_WG * SimTK::Vec3(f.x, f.y, f.z), M = ~R_WG * SimTK::Vec3(m.x, m.y, m.z);
  if (msg->header.frame_id != world_frame_ || !F.isFinite() || !M.isFinite()) {
    ++p.rejected;  // only world-frame wrenches (force, torque about world's origin)
    return;
  }
  p.samples->insert(msg->header.stamp.toSec(), {F[0], F[1], F[2], M[0], M[1], M[2]});
  release();  // this sample may complete the oldest frames
}

void IdNode::onKinematics(const rtmsk::Kinematics::ConstPtr& msg) {
  rtmsk::Kinematics k = *msg;
  appendEvent(k.events, "id_in");
  if (coordinate_map_.size() != k.names.size()) {
    coordinate_map_.clear();
    for (const auto& name : k.names) coordinate_map_.push_back(model_->findCoordinate(name));
  }
  queue_->push(k.header.stamp.toSec(), k);
  release();  // complete already if its insole samples came first
}

void IdNode::release(bool timeouts, double slack) {
  const double plate_latency = params_.forceplate_latency;
  // Data callbacks release complete frames only (a clock of -inf never times out): see the
  // header's release contract.
  const double now =
      timeouts ? ros::Time::now().toSec() + slack : -std::numeric_limits<double>::infinity();
  while (true) {
    rtmsk::Kinematics k;
    double stamp = 0;
    const sync::ReleaseStatus status = queue_->pop(
        now,
        [&](double t) {
          // (no tf wait: the foot poses come from the frame's own q, see readInsoles)
          for (const auto& in : insoles_) {
            if (!in.samples->hasSampleAtOrAfter(t + wrench_latency_)) return false;
          }
          for (const auto& p : plates_)
            if (!p.samples->hasSampleAtOrAfter(t + plate_latency)) return false;
          return true;
        },
        stamp, k);
    if (status != sync::ReleaseStatus::Ready && status != sync::ReleaseStatus::TimedOut) {
      armTimeout();
      return;
    }
    // The wrenches of this frame are in (or the wait timed out): the wait ends here.
    appendEvent(k.events, "id_wrench");
    solve(k, status == sync::ReleaseStatus::TimedOut);
  }
}

void IdNode::armTimeout() {
  const double due = queue_->nextDue();
  if (due == timer_due_) return;
  timeout_timer_.stop();
  timer_due_ = -1;
  if (!std::isfinite(due)) return;
  // At least 1 us: a zero period would not fire; onTimeout's slack covers the rounding.
  timeout_timer_.setPeriod(ros::Duration(std::max(1e-6, due - ros::Time::now().toSec())));
  timeout_timer_.start();
  timer_due_ = due;
}

void IdNode::onTimeout(const ros::TimerEvent&) {
  timer_due_ = -1;      // fired: a one-shot timer must be started again
  release(true, 1e-6);  // the timer fires at the due time; do not miss it by rounding
}

void IdNode::readInsoles(const ros::Time& stamp) {
  const double t = stamp.toSec();
  model_->setQ(state_, q_);
  model_->system().realize(state_, SimTK::Stage::Position);
  for (size_t i = 0; i < insoles_.size(); ++i) {
    Insole& in = insoles_[i];
    id::InsoleReading& r = readings_[i];
    r.body = in.body_index;
    r.valid = false;
    std::array<double, 3> v{0.0, 0.0, 0.0};
    const sync::LookupStatus ls =
        in.samples->interpolate(t + wrench_latency_, v, params_.max_wrench_gap);
    if (ls != sync::LookupStatus::Exact && ls != sync::LookupStatus::Interpolated) {
      ++in.missing;
      continue;
    }
    // ground <- insole at the kinematics stamp: the foot pose at this frame's q. (A tf lookup
    // of ik_node's ground <- body interpolates when the next frame's tf is in already, which
    // changes the last bits: replays of one bag would not be identical.)
    r.X_GI = model_->bodyPose(state_, in.body_index) * in.X_BI;
    r.normal_force = v[0];
    r.p_IC = SimTK::Vec3(v[1], v[2], 0.0);
    r.valid = true;
  }
}

void IdNode::readPlates(const ros::Time& stamp) {
  wrenches_.clear();
  contacts_.clear();
  const SimTK::Vec3 up = ~R_WG * SimTK::Vec3(0, 0, 1);
  for (Plate& p : plates_) {
    std::array<double, 6> v{};
    const sync::LookupStatus ls = p.samples->interpolate(stamp.toSec() + params_.forceplate_latency,
                                                         v, params_.max_wrench_gap);
    if (ls != sync::LookupStatus::Exact && ls != sync::LookupStatus::Interpolated) {
      ++p.missing;
      continue;
    }
    // The plate's wrench about ground's origin, as OpenSim applies a force at a point with a
    // torque (the same spatial force on the body).
    id::ExternalWrench w;
    w.body = p.body_index;
    w.force = SimTK::Vec3(v[0], v[1], v[2]);
    w.torque = SimTK::Vec3(v[3], v[4], v[5]);
    wrenches_.push_back(w);
    // Contact point for the root estimate: where the line of action passes closest to the foot.
    const double f2 = w.force.normSqr();
    if (!(f2 > 0)) continue;
    const SimTK::Vec3 on_line = w.force % w.torque / f2;  // the line's point nearest the origin
    SimTK::State& s = root_state_;
    const SimTK::Vec3 foot = model_->bodyPose(s, p.body_index) * p.p_sole;
    const SimTK::Vec3 u = w.force / std::sqrt(f2);
    contacts_.push_back(
        {p.body_index, on_line + (~(foot - on_line) * u) * u, std::max(0.0, ~up * w.force)});
  }
}

void IdNode::insoleContacts() {
  contacts_.clear();
  for (const id::InsoleReading& r : readings_) {
    if (!r.valid || !(r.normal_force > 0)) continue;
    const SimTK::Vec3 normal = r.X_GI.R() * SimTK::Vec3(0, 0, 1);
    const SimTK::Vec3 up = ~R_WG * SimTK::Vec3(0, 0, 1);
    contacts_.push_back({r.body, r.X_GI * r.p_IC, std::max(0.0, r.normal_force * (~up * normal))});
  }
}

void IdNode::estimateRoot(const rtmsk::Kinematics& k) {
  if (!root_ || root_->coordinates().empty()) return;
  if (root_mode_ == RootMode::Auto) {
    // Tracked root translations move (marker IK, or ik_node's pelvis accelerometer);
    // orientation-only IK publishes them at rest (its real-time filter leaves round-off of ~1e-16
    // in their rates). Judged per frame: a frame the accelerometer missed (its filter refilling
    // after a gap) gets the stance estimate; a still frame's estimate is still (zero) anyway.
    bool moving = false;
    for (size_t i = 0; i < coordinate_map_.size() && i < k.q.size(); ++i)
      for (int c : root_->coordinates())
        if (coordinate_map_[i] == c &&
            (std::fabs(k.qd[i]) > 1e-6 || std::fabs(k.qdd[i]) > 1e-6))  // (filter round-off)
          moving = true;
    if (moving && !root_tracked_) ROS_INFO("id_node: the kinematics track the root translations");
    root_tracked_ = root_tracked_ || moving;
    if (moving) return;
  }
  if (root_->estimate(q_, qd_, qdd_, contacts_) == id::Status::Ok) ++root_estimated_;
}

void IdNode::updateLatencyEstimate(double t) {
  // The insoles' total normal force at the kinematics instant, latency not corrected.
  double total = 0;
  for (Insole& in : insoles_) {
    std::array<double, 3> v{0.0, 0.0, 0.0};
    const sync::LookupStatus ls = in.samples->interpolate(t, v, params_.max_wrench_gap);
    if (ls != sync::LookupStatus::Exact && ls != sync::LookupStatus::Interpolated) {
      total = std::nan("");
      break;
    }
    total += v[0];
  }
  id::GroundWrench implied;
  if (whole_->compute(q_, qd_, qdd_, implied) != id::Status::Ok) return;
  const SimTK::Vec3 g = model_->gravity();
  lag_->push(g.norm() > 0 ? -(~g * implied.force) / g.norm() : 0.0, total);
  if (++lag_frames_ % 50 != 0) return;  // the correlation search at ~2 Hz
  lag_estimate_ = lag_->estimate();
  if (params_.use_estimated_latency && lag_estimate_.valid) wrench_latency_ = lag_estimate_.lag_s;
}

void IdNode::solve(const rtmsk::Kinematics& k, bool timed_out) {
  rtmsk::Dynamics d;
  d.events = k.events;
  appendEvent(d.events, "id_start");
  if (k.q.size() != k.names.size() || k.qd.size() != k.names.size() ||
      k.qdd.size() != k.names.size()) {
    ++rejected_;
    ROS_WARN_THROTTLE(5.0, "id_node: malformed Kinematics message dropped");
    return;
  }
  // Coordinates the message lacks keep their default values (as OpenSim does).
  for (size_t i = 0; i < model_->coordinates().size(); ++i) {
    q_[i] = model_->coordinates()[i].default_value;
    qd_[i] = qdd_[i] = 0;
  }
  for (size_t i = 0; i < coordinate_map_.size() && i < k.q.size(); ++i) {
    const int c = coordinate_map_[i];
    if (c < 0) continue;
    q_[c] = k.q[i];
    qd_[c] = k.qd[i];
    qdd_[c] = k.qdd[i];
  }
  d.header = k.header;
  model_->setQRaw(root_state_, q_);
  model_->system().realize(root_state_, SimTK::Stage::Position);
  d.wrench_timed_out = timed_out;
  if (use_plates_) {
    readPlates(k.header.stamp);
    estimateRoot(k);
  } else {
    readInsoles(k.header.stamp);
    for (size_t i = 0; i < insoles_.size(); ++i)
      if (!readings_[i].valid) d.missing_insoles.push_back(insoles_[i].side);
    insoleContacts();
    estimateRoot(k);
    if (loads_->assemble(q_, qd_, qdd_, readings_, wrenches_) != id::Status::Ok) {
      ++rejected_;
      ROS_WARN_THROTTLE(5.0, "id_node: frame rejected (non-finite kinematics)");
      return;
    }
  }
  if (lag_ && !insoles_.empty()) updateLatencyEstimate(k.header.stamp.toSec());
  const auto& bodies = model_->bodies();
  for (const id::ExternalWrench& w : wrenches_) {
    geometry_msgs::WrenchStamped ws;
    ws.header.stamp = k.header.stamp;
    ws.header.frame_id = ground_frame_;
    ws.wrench.force.x = w.force[0];
    ws.wrench.force.y = w.force[1];
    ws.wrench.force.z = w.force[2];
    ws.wrench.torque.x = w.torque[0];
    ws.wrench.torque.y = w.torque[1];
    ws.wrench.torque.z = w.torque[2];
    d.wrenches.push_back(ws);
    geometry_msgs::Point p;
    p.x = w.point[0];
    p.y = w.point[1];
    p.z = w.point[2];
    d.wrench_points.push_back(p);
    d.wrench_bodies.push_back(bodies[w.body].name);
    for (const Insole& in : insoles_)
      if (in.body_index == w.body) publishGroundReaction(in, k.header.stamp, w);
  }
  if (id_->solve(q_, qd_, qdd_, wrenches_, tau_) != id::Status::Ok) {
    ++rejected_;
    ROS_WARN_THROTTLE(5.0, "id_node: frame rejected (non-finite input)");
    return;
  }
  ++frames_;
  if (timed_out) {
    ++timed_out_;
    ROS_WARN_THROTTLE(2.0,
                      "id_node: no insole data %.2f s after frame %.3f (missing: %zu); solved "
                      "without it, flagged wrench_timed_out",
                      queue_->delay(), k.header.stamp.toSec(), d.missing_insoles.size());
  }
  for (const auto& c : model_->coordinates()) d.names.push_back(c.name);
  d.q = q_;
  d.qd = qd_;
  d.qdd = qdd_;
  d.generalized_forces = tau_;
  // A timed-out frame (wrench missing) is counted in diagnostics; the stage name stays id_out so
  // latency tools see every frame.
  appendEvent(d.events, "id_out");
  dyn_pub_.publish(d);
  publishJointStates(d);
}

void IdNode::publishJointStates(const rtmsk::Dynamics& d) {
  // The combined joint states: ID's coordinates with their generalized forces as effort.
  sensor_msgs::JointState js;
  js.header = d.header;
  js.name = d.names;
  js.position = d.q;
  js.velocity = d.qd;
  js.effort = d.generalized_forces;
  joint_pub_.publish(js);
}

void IdNode::publishGroundReaction(const Insole& in, const ros::Time& stamp,
                                   const id::ExternalWrench& w) {
  // The wrench about world's origin: force F, torque p x F + the free torque (p the COP).
  const SimTK::Vec3 f = R_WG * w.force, p = R_WG * w.point, m = p % f + R_WG * w.torque;
  geometry_msgs::WrenchStamped ws;
  ws.header.stamp = stamp;
  ws.header.frame_id = world_frame_;
  ws.wrench = toWrenchMsg(f, m);
  in.grf_pub.publish(ws);
}

void IdNode::publishDiagnostics(const ros::TimerEvent&) { diagnostics_.force_update(); }

void IdNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
  s.summary(timed_out_ > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                           : diagnostic_msgs::DiagnosticStatus::OK,
            frames_ ? "solving" : "waiting for kinematics");
  addValue(s, "frames", frames_);
  addValue(s, "wrench timeouts", timed_out_);
  addValue(s, "rejected", rejected_);
  // Frames pushed out of the wait queue unsolved (id_node fell behind by > its capacity).
  addValue(s, "queue overflows", queue_->insertCounts().overflow_evicted);
  for (const auto& in : insoles_) {
    addValue(s, in.side + " insole samples", in.received);
    addValue(s, in.side + " missing at frame", in.missing);
    addValue(s, in.side + " rejected samples", in.rejected);
  }
  for (const auto& p : plates_) {
    addValue(s, p.topic + " samples", p.received);
    addValue(s, p.topic + " missing at frame", p.missing);
    addValue(s, p.topic + " rejected samples", p.rejected);
  }
  addValue(s, "root translation estimated frames", root_estimated_);
  s.add("root translation", root_tracked_ ? "tracked by the kinematics (else the stance foot)"
                            : root_       ? "from the stance foot"
                                          : "as the kinematics give it");
  addValue(s, "wrench latency used (s)", wrench_latency_);
  if (lag_) {
    s.add("insole latency estimate (s)", lag_estimate_.valid ? std::to_string(lag_estimate_.lag_s)
                                                             : "not yet (needs a few strides)");
    addValue(s, "insole latency correlation", lag_estimate_.correlation);
  }
}

}  // namespace rtmsk::ros_layer
