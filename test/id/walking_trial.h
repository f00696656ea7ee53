// The walking trials of the id tests (OpenSim's Gait2354 / Gait2392 subject01_walk1 as OpenSim's
// ID tool prepares them), ik_node's real-time filter and a body point's acceleration on a trial's
// motion: shared by test_ground_reaction and test_root_accelerometer.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "rtmsk/filter/offline.h"
#include "rtmsk/filter/realtime.h"
#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/io/data_path.h"
#include "rtmsk/io/table.h"
#include "rtmsk/model/model.h"

namespace rtmsk::test {

using model::Model;
using SimTK::Vec3;

inline const char* const kGait2354 = "opensim-models/Pipelines/Gait2354_Simbody/";

inline std::shared_ptr<const Model> load(const std::string& rel) {
  return Model::load(io::dataFile(rel));
}

/// The Gait2354 walking trial (subject01_walk1), prepared as OpenSim's ID tool does (6 Hz
/// zero-phase low-pass, quintic splines), and its two force plates, linearly interpolated.
struct Walk {
  std::shared_ptr<const Model> model;
  std::vector<double> time;
  std::vector<std::vector<double>> q, qd, qdd;  // per frame, OpenSim order
  io::Table grf;

  /// Force (N), point (m) and torque (N m) of plate `prefix` ("" right, "1_" left) at t.
  id::ExternalWrench plate(const std::string& prefix, int body, double t) const {
    size_t j = std::upper_bound(grf.time.begin(), grf.time.end(), t) - grf.time.begin();
    j = std::clamp<size_t>(j, 1, grf.rows() - 1);
    const double a = (t - grf.time[j - 1]) / (grf.time[j] - grf.time[j - 1]);
    auto val = [&](const std::string& label) {
      const size_t c = grf.require(label);
      return (1 - a) * grf.at(j - 1, c) + a * grf.at(j, c);
    };
    auto vec = [&](const std::string& p) { return Vec3(val(p + "x"), val(p + "y"), val(p + "z")); };
    id::ExternalWrench w;
    w.body = body;
    w.force = vec(prefix + "ground_force_v");
    w.point = vec(prefix + "ground_force_p");
    w.torque = vec(prefix + "ground_torque_");
    return w;
  }
};

/// One walking trial of the data: model, coordinates (the ID setup's coordinates_file), force
/// plates and OpenSim's ID output of the same setup, over the ID setup's time range.
struct Trial {
  const char* name;
  std::string model, ik, grf, id_reference;
  double t0, t1;
};

inline const Trial& gait2354Trial() {
  static const Trial t{
      "gait2354",
      std::string(kGait2354) + "OutputReference/subject01_simbody.osim",
      std::string(kGait2354) + "OutputReference/subject01_walk1_ik.mot",
      std::string(kGait2354) + "subject01_walk1_grf.mot",
      std::string(kGait2354) + "OutputReference/ResultsInverseDynamics/inverse_dynamics.sto",
      0.4,
      1.6};
  return t;
}

inline const Trial& gait2392Trial() {
  // subject01_Setup_InverseDynamics.xml: 0.4-1.6 s on subject01_walk1_ik.mot (from 0.5 s).
  static const std::string dir = "opensim-models/Pipelines/Gait2392_Simbody/";
  static const Trial t{"gait2392",
                       dir + "OutputReference/subject01_simbody.osim",
                       dir + "subject01_walk1_ik.mot",
                       dir + "subject01_walk1_grf.mot",
                       dir + "OutputReference/ResultsInverseDynamics/InverseDynamicsOutput.sto",
                       0.5,
                       1.6};
  return t;
}

/// `rate_hz` > 0: frames every 1 / rate_hz s from the ID setup's first time (the splines between
/// the motion's rows) instead of the motion's own rows.
inline Walk loadWalk(const Trial& trial = gait2354Trial(), double rate_hz = 0) {
  Walk w;
  w.model = load(trial.model);
  io::Table ik = filter::padAndLowpass(io::readStorage(io::dataFile(trial.ik)), 6.0);
  w.grf = io::readStorage(io::dataFile(trial.grf));
  const auto& coords = w.model->coordinates();
  std::vector<filter::GcvSpline> splines;
  for (const auto& c : coords) {
    std::vector<double> col = ik.column(ik.require(c.name));
    if (c.motion_type == model::MotionType::Rotational)
      for (double& v : col) v *= M_PI / 180;
    splines.emplace_back(5, ik.time, col);
  }
  std::vector<double> times = ik.time;
  if (rate_hz > 0) {
    times.clear();
    for (int k = 0; trial.t0 + k / rate_hz <= trial.t1 + 1e-9; ++k)
      times.push_back(trial.t0 + k / rate_hz);
  }
  for (double t : times) {
    if (t < trial.t0 - 1e-9 || t > trial.t1 + 1e-9) continue;  // the ID setup's time range
    w.time.push_back(t);
    std::vector<double> q, qd, qdd;
    for (const auto& s : splines) {
      q.push_back(s.value(t));
      qd.push_back(s.derivative(t, 1));
      qdd.push_back(s.derivative(t, 2));
    }
    w.q.push_back(q);
    w.qd.push_back(qd);
    w.qdd.push_back(qdd);
  }
  return w;
}

/// ik_node's local polynomial filter (~filter local_polynomial; config/pipeline.yaml's window 19,
/// degree 4, delay 6 samples at 60 Hz: the chain's default before the 6 Hz lowpass_smooth).
inline filter::LocalPolynomialFilter::Parameters chainFilterParameters(int channels) {
  filter::LocalPolynomialFilter::Parameters p;
  p.channels = channels;
  p.rate_hz = 60;
  p.window = 19;
  p.degree = 4;
  p.delay = 6;
  return p;
}

/// The acceleration (m/s^2, ground axes) of the point p_B (m, frame of body `body`, an index into
/// Model::bodies()) on frame i of the walk: a_body + alpha x r + omega x (omega x r). `s` is a
/// scratch state of walk.model.
inline Vec3 pointAcceleration(const Walk& walk, size_t i, int body, const Vec3& p_B,
                              SimTK::State& s) {
  const Model& m = *walk.model;
  m.setQRaw(s, walk.q[i]);
  m.setU(s, walk.qd[i]);
  m.system().realize(s, SimTK::Stage::Velocity);
  SimTK::Vector udot(s.getNU());
  for (size_t k = 0; k < walk.q[i].size(); ++k) udot[m.coordinates()[k].u_index] = walk.qdd[i][k];
  SimTK::Vector_<SimTK::SpatialVec> A;
  m.matter().calcBodyAccelerationFromUDot(s, udot, A);
  const auto& mb = m.matter().getMobilizedBody(m.bodies()[body].mobod);
  const Vec3 r = mb.getBodyTransform(s).R() * p_B, w = mb.getBodyVelocity(s)[0];
  const SimTK::SpatialVec& a_p = A[mb.getMobilizedBodyIndex()];
  return a_p[1] + a_p[0] % r + w % (w % r);
}

}  // namespace rtmsk::test
