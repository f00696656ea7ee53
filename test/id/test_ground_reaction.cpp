// Ground reaction from whole-body dynamics (id/ground_reaction.h): the total wrench equals what
// inverse dynamics needs at the floating base (an independent computation: Newton-Euler through
// the joints), the split between the feet keeps it, and on the Gait2354 walking trial the
// estimate is checked against the force plates and OpenSim's own ID; the root translation
// estimate from the stance foot (id/root_translation.h) restores what orientation-only
// kinematics lose, on the Gait2354 and Gait2392 walking trials against OpenSim's ID outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "rtmsk/filter/insole_smoother.h"
#include "rtmsk/filter/offline.h"
#include "rtmsk/filter/realtime.h"
#include "rtmsk/id/ground_reaction.h"
#include "rtmsk/id/root_translation.h"
#include "rtmsk/io/data_path.h"
#include "rtmsk/io/table.h"
#include "rtmsk/sensors/insole_frame.h"
#include "rtmsk/sim/insole_error_model.h"
#include "rtmsk/sim/insole_synthesizer.h"
#include "rtmsk/sync/lag_estimator.h"
#include "walking_trial.h"

namespace {

using rtmsk::id::ExternalWrench;
using rtmsk::id::FootContact;
using rtmsk::id::GroundWrench;
using rtmsk::id::InverseDynamics;
using rtmsk::id::Status;
using rtmsk::id::WholeBodyDynamics;
using rtmsk::model::Model;
using rtmsk::test::chainFilterParameters;
using rtmsk::test::gait2354Trial;
using rtmsk::test::gait2392Trial;
using rtmsk::test::kGait2354;
using rtmsk::test::load;
using rtmsk::test::loadWalk;
using rtmsk::test::pointAcceleration;
using rtmsk::test::Trial;
using rtmsk::test::Walk;
using SimTK::Vec3;

/// The model's free root joint (parent ground, 6 coordinates), or null.
const rtmsk::model::JointInfo* rootJoint(const Model& m) {
  for (const auto& j : m.joints())
    if (j.parent_body == 0 && j.coordinates.size() == 6) return &j;
  return nullptr;
}

/// The published chain's split (shares by the normal forces, the insoles' COPs): the rule the
/// root-translation tables of the README are measured with.
rtmsk::id::SplitOptions normalsSplit() {
  rtmsk::id::SplitOptions o;
  o.shares = rtmsk::id::SplitShares::Normals;
  o.cop_shift = 0.0;
  o.pivot_height = 0.0;
  return o;
}

TEST(GroundReaction, TotalWrenchIsWhatTheFloatingBaseNeeds) {
  // Applying the estimated total on the root body leaves no generalized force on the 6 root
  // coordinates: ID's recursive pass (an independent Newton-Euler) agrees with the sums.
  for (const char* rel :
       {"opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim",
        "opensim-models/Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim",
        "opensim-models/Models/Rajagopal/Rajagopal2016.osim"}) {
    const auto model = load(rel);
    const rtmsk::model::JointInfo* root = rootJoint(*model);
    ASSERT_TRUE(root) << rel;
    const size_t n = model->coordinates().size();
    WholeBodyDynamics whole(model);
    InverseDynamics id(model);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> q(n), qd(n), qdd(n), tau(n);
      for (size_t k = 0; k < n; ++k) {
        const auto& c = model->coordinates()[k];
        const double lo = std::max(c.range_min, -1.0), hi = std::min(c.range_max, 1.0);
        q[k] = lo + (hi - lo) * (0.5 + 0.5 * u(rng));
        qd[k] = 2 * u(rng);
        qdd[k] = 10 * u(rng);
      }
      GroundWrench total;
      ASSERT_EQ(whole.compute(q, qd, qdd, total), Status::Ok);
      ExternalWrench w;
      w.body = root->child_body;
      w.force = total.force;
      w.point = Vec3(0);
      w.torque = total.moment;
      ASSERT_EQ(id.solve(q, qd, qdd, {w}, tau), Status::Ok);
      for (int k : root->coordinates)
        worst = std::max(worst, std::fabs(tau[k]) / (1.0 + total.force.norm()));
    }
    std::printf("%s: worst root residual / (1 + |F|) %.3e\n", rel, worst);
    EXPECT_LT(worst, 1e-9) << rel;
  }
}

TEST(GroundReaction, RejectsWrongSizesAndNonFiniteInput) {
  const auto model = load(std::string(kGait2354) + "OutputReference/subject01_simbody.osim");
  WholeBodyDynamics whole(model);
  const size_t n = model->coordinates().size();
  GroundWrench t;
  EXPECT_EQ(
      whole.compute(std::vector<double>(n - 1), std::vector<double>(n), std::vector<double>(n), t),
      Status::Rejected);
  std::vector<double> q(n, 0.0);
  q[3] = std::nan("");
  EXPECT_EQ(whole.compute(q, std::vector<double>(n), std::vector<double>(n), t), Status::Rejected);
  // At rest the total is the weight, upwards (ground y up), through the mass centre.
  ASSERT_EQ(
      whole.compute(std::vector<double>(n), std::vector<double>(n), std::vector<double>(n), t),
      Status::Ok);
  EXPECT_NEAR(t.force[1], whole.totalMass() * 9.80665, 1e-6);
  EXPECT_NEAR(t.force[0], 0, 1e-9);
  EXPECT_NEAR(t.force[2], 0, 1e-9);
}

TEST(GroundReaction, SplitKeepsTheTotalAndFollowsTheNormalForces) {
  GroundWrench total;
  total.force = Vec3(80, 700, -20);
  const Vec3 up(0, 1, 0), com(0.6, 1.0, 0.0);
  const Vec3 cop_r(0.3, 0, 0.1), cop_l(0.9, 0, -0.1);
  total.moment = cop_r % (0.25 * total.force) + cop_l % (0.75 * total.force) + Vec3(0, 6, 0);
  std::vector<FootContact> feet{{5, 100.0, cop_r}, {9, 300.0, cop_l}};
  std::vector<ExternalWrench> out;
  rtmsk::id::SplitOptions options = normalsSplit();
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].body, 5);
  EXPECT_EQ(out[1].body, 9);
  EXPECT_EQ(out[0].point, cop_r);
  // Vertical by the normal forces; together exactly the total force and vertical moment.
  EXPECT_NEAR(out[0].force[1], 175.0, 1e-12);
  const GroundWrench back = rtmsk::id::totalOf(out);
  EXPECT_NEAR((back.force - total.force).norm(), 0, 1e-12);
  EXPECT_NEAR(back.moment[1], total.moment[1], 1e-12);
  // Double support: the trailing (right, behind the mass centre) foot pushes forward and the
  // leading one brakes, by the COP -> mass centre directions of their vertical forces (175 N,
  // 525 N): guesses +52.5 N and -157.5 N in x, and the +185 N they leave of the total's 80 N x
  // shared 1:3.
  EXPECT_NEAR(out[0].force[0], 52.5 + 0.25 * 185.0, 1e-12);
  EXPECT_NEAR(out[1].force[0], -157.5 + 0.75 * 185.0, 1e-12);
  EXPECT_EQ(out[0].torque[0], 0.0);
  // Whole-body COP shares: the total acts at 0.25 cop_r + 0.75 cop_l, as the normals say, so
  // the same split.
  options.shares = rtmsk::id::SplitShares::Moment;
  std::vector<ExternalWrench> by_moment;
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, by_moment);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR((by_moment[i].force - out[i].force).norm(), 0, 1e-9);
  // Insoles that read 1:1 where the moment says 1:3: the least-squares blend of the two,
  // lambda_r = (2 r / s_r^2 + d.(c - p_l) / s_c^2) / (2 / s_r^2 + |d|^2 / s_c^2), d = p_r - p_l.
  feet[0].normal_force = feet[1].normal_force = 200.0;
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, by_moment);
  const Vec3 d = cop_r - cop_l, c = 0.25 * cop_r + 0.75 * cop_l;
  const double wr = 1 / (options.ratio_sigma * options.ratio_sigma),
               wc = 1 / (options.cop_sigma * options.cop_sigma);
  const double lambda_r = (2 * 0.5 * wr + wc * (~d * (c - cop_l))) / (2 * wr + wc * (~d * d));
  EXPECT_NEAR(by_moment[0].force[1], 700.0 * lambda_r, 1e-9);
  EXPECT_NEAR(by_moment[1].force[1], 700.0 * (1 - lambda_r), 1e-9);
  EXPECT_EQ(by_moment[0].point, cop_r);
  // ... and with the COP shift the feet's forces give the total moment, horizontal parts too.
  options.cop_shift = 1.0;
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, by_moment);
  const GroundWrench shifted = rtmsk::id::totalOf(by_moment);
  EXPECT_NEAR((shifted.moment - total.moment).norm(), 0, 1e-9);
  EXPECT_NEAR((shifted.force - total.force).norm(), 0, 1e-9);
  const Vec3 shift = by_moment[0].point - cop_r;
  EXPECT_NEAR((by_moment[1].point - cop_l - shift).norm(), 0, 1e-12);  // one shift for both
  EXPECT_NEAR(shift.norm(), (c - (lambda_r * cop_r + (1 - lambda_r) * cop_l)).norm(), 1e-9);
  options.cop_shift = 0.0;
  feet[0].normal_force = 100.0;
  feet[1].normal_force = 300.0;
  options.shares = rtmsk::id::SplitShares::Normals;
  // Measured normal forces kept as the vertical components.
  options.measured_normal = true;
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, out);
  EXPECT_NEAR(out[0].force[1], 100.0, 1e-12);
  EXPECT_NEAR(out[1].force[1], 300.0, 1e-12);
  options.measured_normal = false;

  // Single support: all on the stance foot; flight: nothing.
  feet[0].normal_force = -3;  // an insole offset below zero reads as unloaded
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, out);
  EXPECT_NEAR((out[1].force - total.force).norm(), 0, 1e-12);
  EXPECT_NEAR(out[0].force.norm(), 0, 1e-12);
  feet[1].normal_force = 10;
  rtmsk::id::splitGroundReaction(total, com, up, feet, options, out);
  EXPECT_EQ(out[0].force.norm() + out[1].force.norm() + out[1].torque.norm(), 0.0);
}

TEST(GroundReaction, WholeBodyCopIsWhereTheTotalActs) {
  // A force at a known point on a floor plane plus a free moment about the plane's normal: the
  // COP formula gives the point back, for ground's y up and for a tilted vertical.
  for (const Vec3& up : {Vec3(0, 1, 0), Vec3(0.1, 0.95, -0.2).normalize()}) {
    const double height = 0.07;
    const Vec3 along = (up % Vec3(0, 0, 1)).normalize(), across = up % along;
    const Vec3 p = 0.4 * along - 0.15 * across + height * up;
    GroundWrench total;
    total.force = 650.0 * up + 40.0 * along - 25.0 * across;
    total.moment = p % total.force + 3.0 * up;
    Vec3 cop;
    ASSERT_TRUE(rtmsk::id::wholeBodyCop(total, up, height, 20.0, cop));
    EXPECT_NEAR((cop - p).norm(), 0, 1e-12);
    total.force = 10.0 * up;  // too light: no COP
    EXPECT_FALSE(rtmsk::id::wholeBodyCop(total, up, height, 20.0, cop));
    total.force = Vec3(std::nan(""), 1e3, 0);
    EXPECT_FALSE(rtmsk::id::wholeBodyCop(total, up, height, 20.0, cop));
  }
}

// N m RMS (hip, knee, ankle): ID with the plates and the root estimate against OpenSim's ID.
const double kPlatesBound[] = {4.5, 1.2, 0.15};

double rms(const std::vector<double>& e) {
  double s = 0;
  for (double x : e) s += x * x;
  return std::sqrt(s / e.size());
}

TEST(GroundReaction, WalkingTotalAgainstTheForcePlates) {
  const Walk walk = loadWalk();
  const int calcn_r = walk.model->findBody("calcn_r"), calcn_l = walk.model->findBody("calcn_l");
  WholeBodyDynamics whole(walk.model);
  std::vector<double> ex, ey, ez, peak;
  for (size_t i = 0; i < walk.time.size(); ++i) {
    GroundWrench est;
    ASSERT_EQ(whole.compute(walk.q[i], walk.qd[i], walk.qdd[i], est), Status::Ok);
    const GroundWrench plates = rtmsk::id::totalOf(
        {walk.plate("", calcn_r, walk.time[i]), walk.plate("1_", calcn_l, walk.time[i])});
    ex.push_back(est.force[0] - plates.force[0]);
    ey.push_back(est.force[1] - plates.force[1]);
    ez.push_back(est.force[2] - plates.force[2]);
    peak.push_back(plates.force[1]);
  }
  const double weight = whole.totalMass() * 9.80665;
  std::printf("%zu frames, model weight %.1f N, peak vertical GRF %.1f N\n", walk.time.size(),
              weight, *std::max_element(peak.begin(), peak.end()));
  std::printf("estimated - force plates RMS: x (anterior) %.1f N, y (vertical) %.1f N, z %.1f N\n",
              rms(ex), rms(ey), rms(ez));
  // The trial's marker kinematics and the scaled model's masses limit this (OpenSim's own ID
  // of the trial has pelvis residual forces of the same size); bounds from this data.
  EXPECT_LT(rms(ex), 40.0);
  EXPECT_LT(rms(ey), 80.0);
  EXPECT_LT(rms(ez), 25.0);
}

TEST(GroundReaction, InsoleLatencyFromTheWalkingTrial) {
  // The plates' total vertical force as a late insole stream (stamped L after the instant it
  // measured) against the vertical reaction the kinematics imply: the lag estimator finds L.
  const Walk walk = loadWalk();
  const int calcn_r = walk.model->findBody("calcn_r"), calcn_l = walk.model->findBody("calcn_l");
  WholeBodyDynamics whole(walk.model);
  for (double latency : {0.0, 0.05, 0.1, 0.15}) {
    rtmsk::sync::LagEstimatorOptions o;
    o.rate_hz = 60;  // the trial's kinematics
    o.window_s = 0.9;
    o.max_lag_s = 0.25;
    rtmsk::sync::LagEstimator lag(o);
    for (size_t i = 0; i < walk.time.size(); ++i) {
      GroundWrench est;
      ASSERT_EQ(whole.compute(walk.q[i], walk.qd[i], walk.qdd[i], est), Status::Ok);
      const double t = walk.time[i] - latency;
      const double insoles =
          walk.plate("", calcn_r, t).force[1] + walk.plate("1_", calcn_l, t).force[1];
      lag.push(est.force[1], insoles);
    }
    const auto e = lag.estimate();
    std::printf("insole latency %.3f s: estimated %.4f s (correlation %.3f, %zu frames)\n", latency,
                e.lag_s, e.correlation, walk.time.size());
    ASSERT_TRUE(e.valid);
    // The kinematics-implied force of this trial (marker IK, 6 Hz) runs 11-21 ms behind the plates
    // over its one-stride window, so the estimate is good to a frame and a half here.
    EXPECT_NEAR(e.lag_s, latency, 1.5 / o.rate_hz);
    EXPECT_GT(e.correlation, 0.9);
  }
}

TEST(GroundReaction, ShearEstimateMovesIdTowardsOpenSimsForcePlateId) {
  // Ideal insoles measure each plate's normal force and COP only. ID with that alone, and with
  // the whole-body estimate split by those normal forces, against OpenSim's ID with the plates.
  const Walk walk = loadWalk();
  const Model& m = *walk.model;
  const rtmsk::io::Table ref = rtmsk::io::readStorage(rtmsk::io::dataFile(
      std::string(kGait2354) + "OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"));
  const int calcn_r = m.findBody("calcn_r"), calcn_l = m.findBody("calcn_l");
  const std::vector<std::string> joints{"hip_flexion_r", "knee_angle_r", "ankle_angle_r",
                                        "hip_flexion_l", "knee_angle_l", "ankle_angle_l"};
  WholeBodyDynamics whole(walk.model);
  InverseDynamics id(walk.model);
  std::vector<std::vector<double>> err_plates(joints.size()), err_normal(joints.size()),
      err_shear(joints.size()), err_shear_measured(joints.size());
  std::vector<double> tau(m.coordinates().size());
  std::vector<ExternalWrench> split, split_measured;
  for (size_t i = 0; i < walk.time.size(); ++i) {
    const double t = walk.time[i];
    size_t r = 0;
    while (r + 1 < ref.rows() && std::fabs(ref.time[r + 1] - t) < std::fabs(ref.time[r] - t)) ++r;
    ASSERT_NEAR(ref.time[r], t, 1e-6);
    const std::vector<ExternalWrench> plates{walk.plate("", calcn_r, t),
                                             walk.plate("1_", calcn_l, t)};
    std::vector<ExternalWrench> normal = plates;
    std::vector<FootContact> feet;
    for (ExternalWrench& w : normal) {
      w.force = Vec3(0, std::max(0.0, w.force[1]), 0);
      w.torque = Vec3(0);
      feet.push_back({w.body, w.force[1], w.point});
    }
    GroundWrench est;
    ASSERT_EQ(whole.compute(walk.q[i], walk.qd[i], walk.qdd[i], est), Status::Ok);
    rtmsk::id::SplitOptions options = normalsSplit();
    rtmsk::id::splitGroundReaction(est, whole.massCenter(), Vec3(0, 1, 0), feet, options, split);
    options.measured_normal = true;
    rtmsk::id::splitGroundReaction(est, whole.massCenter(), Vec3(0, 1, 0), feet, options,
                                   split_measured);
    const std::vector<std::vector<ExternalWrench>> cases{plates, normal, split, split_measured};
    std::vector<std::vector<double>>* errs[] = {&err_plates, &err_normal, &err_shear,
                                                &err_shear_measured};
    for (size_t c = 0; c < cases.size(); ++c) {
      ASSERT_EQ(id.solve(walk.q[i], walk.qd[i], walk.qdd[i], cases[c], tau), Status::Ok);
      for (size_t j = 0; j < joints.size(); ++j)
        (*errs[c])[j].push_back(tau[m.findCoordinate(joints[j])] -
                                ref.at(r, ref.require(joints[j] + "_moment")));
    }
  }
  // Bounds per joint kind (hip, knee, ankle) from this trial, both split variants.
  const double bound_estimated[] = {17.0, 10.0, 4.0}, bound_measured[] = {15.5, 9.0, 2.5};
  for (size_t j = 0; j < joints.size(); ++j) {
    std::printf(
        "%-14s RMS vs OpenSim ID (N m): plates %.2f | normal only %.2f | + estimated "
        "shear %.2f | + estimated shear, measured normal %.2f\n",
        joints[j].c_str(), rms(err_plates[j]), rms(err_normal[j]), rms(err_shear[j]),
        rms(err_shear_measured[j]));
    // Our ID with the plates reproduces OpenSim's (the plates are interpolated, not splined).
    EXPECT_LT(rms(err_plates[j]), 0.05) << joints[j];
    EXPECT_LT(rms(err_shear[j]), bound_estimated[j % 3]) << joints[j];
    EXPECT_LT(rms(err_shear_measured[j]), bound_measured[j % 3]) << joints[j];
    EXPECT_LT(rms(err_shear[j]), 0.7 * rms(err_normal[j])) << joints[j];
  }
}

TEST(RootTranslation, RejectsBadInputAndZeroesRatesInFlight) {
  const auto model = load(gait2354Trial().model);
  rtmsk::id::RootTranslationEstimator root(model);
  ASSERT_EQ(root.coordinates().size(), 3u);
  EXPECT_EQ(model->coordinates()[root.coordinates()[0]].name, "pelvis_tx");
  const size_t n = model->coordinates().size();
  std::vector<double> q(n, 0.0), qd(n, 0.5), qdd(n, 2.0);
  const int calcn_r = model->findBody("calcn_r");
  bool loaded = true;
  std::vector<double> short_q(n - 1);
  EXPECT_EQ(root.estimate(short_q, qd, qdd, {}), Status::Rejected);
  EXPECT_EQ(root.estimate(q, qd, qdd, {{99, Vec3(0), 500.0}}), Status::Rejected);
  EXPECT_EQ(root.estimate(q, qd, qdd, {{calcn_r, Vec3(std::nan(""), 0, 0), 500.0}}),
            Status::Rejected);
  EXPECT_EQ(qd[root.coordinates()[0]], 0.5);  // untouched when rejected
  // Below the minimum weight (flight): the root translation rates are zero.
  ASSERT_EQ(root.estimate(q, qd, qdd, {{calcn_r, Vec3(0), 5.0}}, &loaded), Status::Ok);
  EXPECT_FALSE(loaded);
  for (int c : root.coordinates()) EXPECT_EQ(qd[c] + qdd[c], 0.0);
  EXPECT_EQ(qd[root.coordinates()[0] + 3], 0.5);  // other coordinates as given
  // Loaded: the contact point then has zero velocity and acceleration (checked through the
  // model's station velocity and a finite difference of it).
  ASSERT_EQ(root.estimate(q, qd, qdd, {{calcn_r, Vec3(0.3, 0.0, 0.1), 600.0}}, &loaded),
            Status::Ok);
  EXPECT_TRUE(loaded);
  SimTK::State s = model->defaultState();
  const auto stationVelocity = [&](const std::vector<double>& qq, const std::vector<double>& uu,
                                   const Vec3& p_B) {
    model->setQRaw(s, qq);
    model->setU(s, uu);
    model->system().realize(s, SimTK::Stage::Velocity);
    return model->stationVelocity(s, calcn_r, p_B);
  };
  model->setQRaw(s, q);
  model->system().realize(s, SimTK::Stage::Position);
  const Vec3 p_B = ~model->bodyPose(s, calcn_r) * Vec3(0.3, 0.0, 0.1);
  EXPECT_LT(stationVelocity(q, qd, p_B).norm(), 1e-12);
  const double h = 1e-6;
  std::vector<double> q2(n), qd2(n);
  for (size_t k = 0; k < n; ++k) {
    q2[k] = q[k] + h * qd[k];
    qd2[k] = qd[k] + h * qdd[k];
  }
  EXPECT_LT((stationVelocity(q2, qd2, p_B) / h).norm(), 1e-4);
}

/// The root translations as orientation-only IK leaves them: defaults, rates zero.
void untrack(const Model& m, const std::vector<int>& root, std::vector<double>& q,
             std::vector<double>& qd, std::vector<double>& qdd) {
  for (int c : root) {
    q[c] = m.coordinates()[c].default_value;
    qd[c] = qdd[c] = 0;
  }
}

/// The plates at t, and as the chain sees them on a model posed elsewhere (s_moved: the loads'
/// points moved with the feet from OpenSim's pose s_true, as the insoles' COPs are).
struct TrialLoads {
  std::vector<ExternalWrench> plates, moved;
  std::vector<rtmsk::id::ContactPoint> contacts;  // at the moved points
  std::vector<FootContact> feet, feet_true;       // vertical force at the moved / true points
};

TrialLoads trialLoads(const Walk& walk, double t, const SimTK::State& s_true,
                      const SimTK::State& s_moved) {
  const Model& m = *walk.model;
  TrialLoads l;
  l.plates = {walk.plate("", m.findBody("calcn_r"), t), walk.plate("1_", m.findBody("calcn_l"), t)};
  l.moved = l.plates;
  for (size_t k = 0; k < l.moved.size(); ++k) {
    ExternalWrench& w = l.moved[k];
    w.point = m.bodyPose(s_moved, w.body) * (~m.bodyPose(s_true, w.body) * w.point);
    const double fy = std::max(0.0, w.force[1]);
    l.contacts.push_back({w.body, w.point, fy});
    l.feet.push_back({w.body, fy, w.point});
    l.feet_true.push_back({w.body, fy, l.plates[k].point});
  }
  return l;
}

/// ID errors against OpenSim's ID of a trial, per case and joint (N m).
class IdScore {
 public:
  IdScore(const Walk& walk, const Trial& trial, int cases, std::vector<std::string> joints)
      : m_(*walk.model),
        ref_(rtmsk::io::readStorage(rtmsk::io::dataFile(trial.id_reference))),
        joints_(std::move(joints)),
        err_(cases, std::vector<std::vector<double>>(joints_.size())),
        id_(walk.model),
        whole_(walk.model),
        tau_(m_.coordinates().size()) {}

  /// The reference row at t; false when the reference has no row there.
  bool at(double t) {
    row_ = 0;
    while (row_ + 1 < ref_.rows() &&
           std::fabs(ref_.time[row_ + 1] - t) < std::fabs(ref_.time[row_] - t))
      ++row_;
    next_ = 0;
    return std::fabs(ref_.time[row_] - t) <= 1e-5;
  }
  /// The reference at t between its rows (linear, as test_forceplate_replay compares); false
  /// outside them.
  bool between(double t) {
    if (ref_.rows() < 2 || t < ref_.time.front() || t > ref_.time.back()) return false;
    const auto it = std::upper_bound(ref_.time.begin(), ref_.time.end(), t);
    row_ = std::min<size_t>(it - ref_.time.begin(), ref_.rows() - 1) - 1;
    next_ = (t - ref_.time[row_]) / (ref_.time[row_ + 1] - ref_.time[row_]);
    return true;
  }
  /// ID with `loads` against the reference row of the last at().
  void record(int c, const std::vector<double>& q, const std::vector<double>& qd,
              const std::vector<double>& qdd, const std::vector<ExternalWrench>& loads) {
    ASSERT_EQ(id_.solve(q, qd, qdd, loads, tau_), Status::Ok);
    for (size_t j = 0; j < joints_.size(); ++j) {
      const size_t col = ref_.require(joints_[j] + "_moment");
      const double r = ref_.at(row_, col);
      err_[c][j].push_back(tau_[m_.findCoordinate(joints_[j])] -
                           (next_ > 0 ? r + next_ * (ref_.at(row_ + 1, col) - r) : r));
    }
  }
  /// ID with the whole-body total (or `given`) split between `feet`.
  void shear(int c, const std::vector<double>& q, const std::vector<double>& qd,
             const std::vector<double>& qdd, const std::vector<FootContact>& feet,
             const GroundWrench* given = nullptr,
             const rtmsk::id::SplitOptions& options = normalsSplit()) {
    GroundWrench est;
    ASSERT_EQ(whole_.compute(q, qd, qdd, est), Status::Ok);
    if (given) est = *given;
    rtmsk::id::splitGroundReaction(est, whole_.massCenter(), Vec3(0, 1, 0), feet, options, split_);
    record(c, q, qd, qdd, split_);
  }
  double rms(int c, size_t j) const { return ::rms(err_[c][j]); }
  size_t frames() const { return err_[0][0].size(); }
  void print(const char* const* labels) const {
    for (size_t c = 0; c < err_.size(); ++c)
      std::printf(
          "  %-38s RMS vs OpenSim ID (N m, r / l): hip %5.2f / %5.2f  knee %5.2f / %5.2f"
          "  ankle %5.2f / %5.2f\n",
          labels[c], rms(c, 0), rms(c, 3), rms(c, 1), rms(c, 4), rms(c, 2), rms(c, 5));
  }

 private:
  const Model& m_;
  rtmsk::io::Table ref_;
  std::vector<std::string> joints_;
  std::vector<std::vector<std::vector<double>>> err_;
  InverseDynamics id_;
  WholeBodyDynamics whole_;
  std::vector<double> tau_;
  std::vector<ExternalWrench> split_;
  size_t row_ = 0;
  double next_ = 0;  // weight of row_ + 1 (between())
};

const std::vector<std::string> kLegJoints{"hip_flexion_r", "knee_angle_r", "ankle_angle_r",
                                          "hip_flexion_l", "knee_angle_l", "ankle_angle_l"};

TEST(RootTranslation, StanceFootRestoresTheJointTorques) {
  // OpenSim's IK motion with the pelvis translations replaced by their defaults (the plates'
  // points moved with the feet, as the insoles' COPs are): ID with the plates, and the insoles'
  // normal force + estimated shear, without and with the root estimate, against OpenSim's
  // force-plate ID of the same trial.
  enum { kTrue, kFixed, kEstimated, kShearFixed, kShearEstimated, kShearTrue, kCases };
  const char* labels[kCases] = {"plates, OpenSim IK",     "plates, root untracked",
                                "plates, root estimated", "shear, root untracked",
                                "shear, root estimated",  "shear, OpenSim IK"};
  for (const Trial* trial : {&gait2354Trial(), &gait2392Trial()}) {
    const Walk walk = loadWalk(*trial);
    const Model& m = *walk.model;
    rtmsk::id::RootTranslationEstimator root(walk.model);
    ASSERT_EQ(root.coordinates().size(), 3u) << trial->name;
    IdScore score(walk, *trial, kCases, kLegJoints);
    SimTK::State s_true = m.defaultState(), s_fixed = m.defaultState();
    std::vector<double> acc_err[3];
    for (size_t i = 0; i < walk.time.size(); ++i) {
      const double t = walk.time[i];
      if (!score.at(t)) continue;
      std::vector<double> qf = walk.q[i], qdf = walk.qd[i], qddf = walk.qdd[i];
      untrack(m, root.coordinates(), qf, qdf, qddf);
      m.setQRaw(s_true, walk.q[i]);
      m.setQRaw(s_fixed, qf);
      m.system().realize(s_true, SimTK::Stage::Position);
      m.system().realize(s_fixed, SimTK::Stage::Position);
      const TrialLoads l = trialLoads(walk, t, s_true, s_fixed);
      std::vector<double> qde = qdf, qdde = qddf;
      bool loaded = false;
      ASSERT_EQ(root.estimate(qf, qde, qdde, l.contacts, &loaded), Status::Ok);
      for (int k = 0; k < 3; ++k)
        acc_err[k].push_back(qdde[root.coordinates()[k]] - walk.qdd[i][root.coordinates()[k]]);
      score.record(kTrue, walk.q[i], walk.qd[i], walk.qdd[i], l.plates);
      score.record(kFixed, qf, qdf, qddf, l.moved);
      score.record(kEstimated, qf, qde, qdde, l.moved);
      score.shear(kShearFixed, qf, qdf, qddf, l.feet);
      score.shear(kShearEstimated, qf, qde, qdde, l.feet);
      score.shear(kShearTrue, walk.q[i], walk.qd[i], walk.qdd[i], l.feet_true);
    }
    ASSERT_GT(score.frames(), 50u) << trial->name;
    std::printf(
        "%s, %zu frames: estimated - OpenSim IK pelvis acceleration RMS x %.2f, y %.2f, "
        "z %.2f m/s^2\n",
        trial->name, score.frames(), rms(acc_err[0]), rms(acc_err[1]), rms(acc_err[2]));
    score.print(labels);
    for (size_t j = 0; j < kLegJoints.size(); ++j) {
      // With the plates: the estimate takes back most of what the untracked root loses, and ID
      // stays near OpenSim's; with the estimated shear it is what makes the shear usable.
      const std::string& name = kLegJoints[j];
      EXPECT_LT(score.rms(kEstimated, j), 0.7 * score.rms(kFixed, j)) << trial->name << name;
      EXPECT_LT(score.rms(kEstimated, j), kPlatesBound[j % 3]) << trial->name << name;
      EXPECT_LT(score.rms(kShearEstimated, j), 0.75 * score.rms(kShearFixed, j))
          << trial->name << name;
    }
  }
}
}  // namespace

namespace {

/// The chain's kinematics offline: the trial's raw IK motion (marker IK, 60 Hz, as the simulated
/// IMUs follow it) through ik_node's local polynomial filter (window 19, degree 4, delay 6 samples
/// at 60 Hz) or `custom` (at its own rate: the motion resampled to it), each output at the
/// instant it refers to.
Walk chainWalk(const Trial& trial, const Walk& opensim,
               rtmsk::filter::WindowedKernelFilter* custom = nullptr) {
  Walk w;
  w.model = opensim.model;
  w.grf = opensim.grf;
  const rtmsk::io::Table ik = rtmsk::io::readStorage(rtmsk::io::dataFile(trial.ik));
  const auto& coords = w.model->coordinates();
  rtmsk::filter::LocalPolynomialFilter own(chainFilterParameters(static_cast<int>(coords.size())));
  rtmsk::filter::WindowedKernelFilter& filter = custom ? *custom : own;
  std::vector<size_t> cols;
  for (const auto& c : coords) cols.push_back(ik.require(c.name));
  std::vector<double> x(coords.size());
  // At the filter's rate from the motion's first time, linear between its rows (as
  // rtmsk_synth_imu --rate gives the simulated IMUs; at the motion's own rate: its rows).
  for (int n = 0; ik.time.front() + n / filter.rate() <= ik.time.back() + 1e-9; ++n) {
    const double t = ik.time.front() + n / filter.rate();
    const size_t i = std::clamp<size_t>(
        std::upper_bound(ik.time.begin(), ik.time.end(), t + 1e-9) - ik.time.begin(), 1,
        ik.rows() - 1);
    const double a = std::min(1.0, (t - ik.time[i - 1]) / (ik.time[i] - ik.time[i - 1]));
    for (size_t k = 0; k < coords.size(); ++k) {
      x[k] = ik.at(i - 1, cols[k]) + a * (ik.at(i, cols[k]) - ik.at(i - 1, cols[k]));
      if (coords[k].motion_type == rtmsk::model::MotionType::Rotational) x[k] *= M_PI / 180;
    }
    if (filter.push(t, x.data(), static_cast<int>(x.size())) != rtmsk::filter::FilterStatus::kOk)
      continue;
    const auto& o = filter.output();
    w.time.push_back(o.t);
    w.q.emplace_back(o.q.data(), o.q.data() + o.q.size());
    w.qd.emplace_back(o.qd.data(), o.qd.data() + o.qd.size());
    w.qdd.emplace_back(o.qdd.data(), o.qdd.data() + o.qdd.size());
  }
  return w;
}

/// A pelvis accelerometer at p_imu on OpenSim's motion (its point's acceleration, ground axes)
/// through the chain's filter (the value at the same delay), at the instants acc_t; checks on
/// the way that the point's acceleration gives back the root translation accelerations.
void pelvisAccelerometer(const Walk& walk, rtmsk::id::RootTranslationEstimator& root, int pelvis,
                         const Vec3& p_imu, std::vector<double>& acc_t, std::vector<Vec3>& acc,
                         rtmsk::filter::WindowedKernelFilter* custom = nullptr) {
  rtmsk::filter::LocalPolynomialFilter own(chainFilterParameters(3));
  rtmsk::filter::WindowedKernelFilter& filter = custom ? *custom : own;
  SimTK::State s = walk.model->defaultState();
  for (size_t i = 0; i < walk.time.size(); ++i) {
    const Vec3 a = pointAcceleration(walk, i, pelvis, p_imu, s);
    std::vector<double> qdd_back = walk.qdd[i];
    for (int c : root.coordinates()) qdd_back[c] = 0;
    ASSERT_EQ(root.fromPointAcceleration(walk.q[i], walk.qd[i], qdd_back, pelvis, p_imu, a),
              Status::Ok);
    for (int c : root.coordinates()) EXPECT_NEAR(qdd_back[c], walk.qdd[i][c], 1e-9);
    if (filter.push(walk.time[i], &a[0], 3) != rtmsk::filter::FilterStatus::kOk) continue;
    const auto& o = filter.output();
    acc_t.push_back(o.t);
    acc.emplace_back(o.q[0], o.q[1], o.q[2]);
  }
}

/// A sacral IMU on the pelvis (config/subjects/gait2354.yaml), body frame (m).
const Vec3 kSacralImu(-0.15, 0.05, 0.0);

/// One frame of the live chain offline: the chain's kinematics with the root translations at
/// their defaults (ik_node: orientations only) and the pelvis accelerometer's root
/// accelerations (qdd_acc), the plates moved with the feet, at chain frame i / OpenSim frame o.
struct ChainFrame {
  double t;
  size_t i, o;
  std::vector<double> q, qd, qdd, qdd_acc;
  TrialLoads loads;
  const SimTK::State* s_chain;
};

/// Calls f(ChainFrame) for every chain frame from trial time 0.62 s that OpenSim's ID has (the
/// accelerometer through `accelerometer_filter`, default the local polynomial of chainWalk).
template <typename F>
void forEachChainFrame(const Walk& walk, const Walk& chain, IdScore& score, F&& f,
                       rtmsk::filter::WindowedKernelFilter* accelerometer_filter = nullptr) {
  const Model& m = *walk.model;
  const int pelvis = m.findBody("pelvis");
  rtmsk::id::RootTranslationEstimator root(walk.model);
  std::vector<double> acc_t;
  std::vector<Vec3> acc;
  pelvisAccelerometer(walk, root, pelvis, kSacralImu, acc_t, acc, accelerometer_filter);
  const auto nearest = [](const std::vector<double>& times, double t) {
    size_t k = 0;
    while (k + 1 < times.size() && std::fabs(times[k + 1] - t) < std::fabs(times[k] - t)) ++k;
    return std::fabs(times[k] - t) <= 1e-5 ? k : times.size();
  };
  SimTK::State s_true = m.defaultState(), s_chain = m.defaultState();
  for (size_t i = 0; i < chain.time.size(); ++i) {
    const double t = chain.time[i];
    const size_t o = nearest(walk.time, t), ai = nearest(acc_t, t);
    if (t < 0.62 - 1e-6 || !score.at(t) || o == walk.time.size() || ai == acc_t.size()) continue;
    m.setQRaw(s_true, walk.q[o]);
    m.system().realize(s_true, SimTK::Stage::Position);
    ChainFrame c{t, i, o, chain.q[i], chain.qd[i], chain.qdd[i], {}, {}, &s_chain};
    untrack(m, root.coordinates(), c.q, c.qd, c.qdd);
    m.setQRaw(s_chain, c.q);
    m.system().realize(s_chain, SimTK::Stage::Position);
    c.loads = trialLoads(walk, t, s_true, s_chain);
    c.qdd_acc = c.qdd;
    ASSERT_EQ(root.fromPointAcceleration(c.q, c.qd, c.qdd_acc, pelvis, kSacralImu, acc[ai]),
              Status::Ok);
    f(c);
  }
}

}  // namespace

TEST(RootTranslation, WhatSeparatesTheChainFromOpenSim) {
  // The live chain's ID against OpenSim's, taken apart offline on the Gait2354 trial: the
  // chain's kinematics (the raw IK motion through ik_node's real-time filter, root translations
  // at their defaults), loads from the plates or the plates' normal force + estimated shear, and
  // the root translation accelerations filtered like the rest, from the stance foot, OpenSim's
  // (6 Hz), or from a pelvis accelerometer (the IMU point's acceleration of OpenSim's motion
  // through the same filter, with the lever arm from the chain's rotations: ik_node's
  // ~root_accelerometer). Also the shear's own floor: OpenSim's kinematics, and the plates'
  // true total split by the insoles.
  enum {
    kPlatesRootFiltered,
    kPlatesRootStance,
    kPlatesRootOpenSim,
    kPlatesRootAccel,
    kShearOpenSim,
    kShearOpenSimPlatesTotal,
    kShearRootFiltered,
    kShearRootStance,
    kShearRootOpenSim,
    kShearRootAccel,
    kCases
  };
  const char* labels[kCases] = {
      "plates, chain, root filtered", "plates, chain, root stance",
      "plates, chain, root 6 Hz",     "plates, chain, root accelerometer",
      "shear, OpenSim kinematics",    "shear, OpenSim, the plates' total split",
      "shear, chain, root filtered",  "shear, chain, root stance",
      "shear, chain, root 6 Hz",      "shear, chain, root accelerometer"};
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial);
  const Walk chain = chainWalk(trial, walk);
  const Model& m = *walk.model;
  const int pelvis = m.findBody("pelvis");
  rtmsk::id::RootTranslationEstimator root(walk.model);
  IdScore score(walk, trial, kCases, kLegJoints);
  forEachChainFrame(walk, chain, score, [&](const ChainFrame& f) {
    const TrialLoads& l = f.loads;
    std::vector<double> qd_st = f.qd, qdd_st = f.qdd, qdd_os = f.qdd, qdd_rf = f.qdd;
    ASSERT_EQ(root.estimate(f.q, qd_st, qdd_st, l.contacts), Status::Ok);
    for (int c : root.coordinates()) {
      qdd_os[c] = walk.qdd[f.o][c];
      qdd_rf[c] = chain.qdd[f.i][c];
    }
    score.record(kPlatesRootFiltered, f.q, f.qd, qdd_rf, l.moved);
    score.record(kPlatesRootStance, f.q, qd_st, qdd_st, l.moved);
    score.record(kPlatesRootOpenSim, f.q, f.qd, qdd_os, l.moved);
    score.record(kPlatesRootAccel, f.q, f.qd, f.qdd_acc, l.moved);
    score.shear(kShearOpenSim, walk.q[f.o], walk.qd[f.o], walk.qdd[f.o], l.feet_true);
    const GroundWrench plate_total = rtmsk::id::totalOf(l.plates);
    score.shear(kShearOpenSimPlatesTotal, walk.q[f.o], walk.qd[f.o], walk.qdd[f.o], l.feet_true,
                &plate_total);
    score.shear(kShearRootFiltered, f.q, f.qd, qdd_rf, l.feet);
    score.shear(kShearRootStance, f.q, qd_st, qdd_st, l.feet);
    score.shear(kShearRootOpenSim, f.q, f.qd, qdd_os, l.feet);
    score.shear(kShearRootAccel, f.q, f.qd, f.qdd_acc, l.feet);
  });
  ASSERT_GT(score.frames(), 50u);
  std::printf("gait2354, chain kinematics, trial time 0.62-1.5 s, %zu frames:\n", score.frames());
  score.print(labels);
  // Bounds from this trial (hip, knee, ankle): the accelerometer takes the root estimate's error
  // out; what stays is the chain's filter (plates) and the shear estimate itself.
  const double plates_bound[] = {5.5, 2.0, 0.4}, shear_bound[] = {18.0, 9.5, 3.2};
  for (size_t j = 0; j < kLegJoints.size(); ++j) {
    const std::string& name = kLegJoints[j];
    EXPECT_LT(score.rms(kPlatesRootAccel, j), plates_bound[j % 3]) << name;
    EXPECT_LT(score.rms(kShearRootAccel, j), shear_bound[j % 3]) << name;
    EXPECT_LT(score.rms(kShearRootAccel, j), 0.6 * score.rms(kShearRootStance, j)) << name;
  }
  // Bad input is rejected (qdd untouched).
  std::vector<double> q0 = walk.q[0], qd0 = walk.qd[0], qdd0 = walk.qdd[0];
  EXPECT_EQ(root.fromPointAcceleration({}, qd0, qdd0, pelvis, kSacralImu, Vec3(0)),
            Status::Rejected);
  EXPECT_EQ(root.fromPointAcceleration(q0, qd0, qdd0, 99, kSacralImu, Vec3(0)), Status::Rejected);
  EXPECT_EQ(root.fromPointAcceleration(q0, qd0, qdd0, pelvis, kSacralImu, Vec3(std::nan(""))),
            Status::Rejected);
  EXPECT_EQ(qdd0, walk.qdd[0]);
}

namespace {

/// ID with the plates on the chain's kinematics through each filter (root translations through
/// it too), at the frames of `walk` in 0.62-1.45 s (the same frames for every filter: the
/// longest delay's last output), against OpenSim's ID at its rows or, `between`, between them.
void scorePlatesThroughFilters(
    const Walk& walk, const Trial& trial,
    const std::vector<std::unique_ptr<rtmsk::filter::WindowedKernelFilter>>& filters,
    IdScore& score, bool between) {
  const Model& m = *walk.model;
  std::vector<Walk> chains;
  for (auto& f : filters) chains.push_back(chainWalk(trial, walk, f.get()));
  SimTK::State s_true = m.defaultState(), s_chain = m.defaultState();
  for (size_t i = 0; i < walk.time.size(); ++i) {
    const double t = walk.time[i];
    if (t < 0.62 - 1e-6 || t > 1.45 + 1e-6 || !(between ? score.between(t) : score.at(t))) continue;
    m.setQRaw(s_true, walk.q[i]);
    m.system().realize(s_true, SimTK::Stage::Position);
    for (size_t c = 0; c < chains.size(); ++c) {
      const Walk& chain = chains[c];
      size_t k = 0;
      while (k + 1 < chain.time.size() && chain.time[k] < t - 1e-6) ++k;
      ASSERT_NEAR(chain.time[k], t, 1e-6) << "filter " << c;
      m.setQRaw(s_chain, chain.q[k]);
      m.system().realize(s_chain, SimTK::Stage::Position);
      const TrialLoads l = trialLoads(walk, t, s_true, s_chain);
      score.record(static_cast<int>(c), chain.q[k], chain.qd[k], chain.qdd[k], l.moved);
    }
  }
}

}  // namespace

TEST(RootTranslation, At100HzTheDefaultFilterMeetsIssue13WithThePlates) {
  // ik_node runs at the sensors' 100 Hz in full_chain.launch (config/sensors_100hz.yaml): the
  // raw IK motion resampled to 100 Hz (as rtmsk_synth_imu --rate 100 feeds the simulated IMUs),
  // through each filter of delay <= 100 ms (the insole link latency: the kinematics are then
  // ready no later than the wrenches), ID with the plates against OpenSim's ID (its rows
  // interpolated), trial time 0.62-1.45 s. Per setting: the delay, the RMS per joint and the qdd
  // noise a white 0.1 deg noise leaves (the kernel's gain: what the filter does to sensor noise).
  using rtmsk::filter::LocalPolynomialFilter;
  using rtmsk::filter::LowPassSmoothFilter;
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial, 100.0);
  const Model& m = *walk.model;
  const int n = static_cast<int>(m.coordinates().size());
  std::vector<std::unique_ptr<rtmsk::filter::WindowedKernelFilter>> filters;
  std::vector<std::string> labels;
  const auto lowpass = [&](int memory, int delay) {
    filters.push_back(std::make_unique<LowPassSmoothFilter>(
        LowPassSmoothFilter::Parameters{n, 100.0, memory, 6.0, delay}));
    labels.push_back("6 Hz lowpass_smooth " + std::to_string(memory) + " / " +
                     std::to_string(delay));
  };
  const auto polynomial = [&](int window, int degree, int delay) {
    filters.push_back(std::make_unique<LocalPolynomialFilter>(
        LocalPolynomialFilter::Parameters{n, 100.0, window, degree, delay}));
    labels.push_back("local polynomial " + std::to_string(window) + " / " + std::to_string(degree) +
                     " / " + std::to_string(delay));
  };
  lowpass(31, 10);        // ik_node's default (config/sensors_100hz.yaml)
  polynomial(31, 4, 10);  // the default before
  for (int memory : {25, 29, 33}) lowpass(memory, 10);
  for (int delay : {5, 7, 8}) lowpass(27, delay);  // (27: the window stays in the walk)
  polynomial(23, 4, 10);
  polynomial(23, 3, 8);
  polynomial(17, 3, 10);
  polynomial(21, 4, 5);  // the 50 ms option (README "Latency")
  IdScore score(walk, trial, static_cast<int>(filters.size()), kLegJoints);
  scorePlatesThroughFilters(walk, trial, filters, score, true);
  ASSERT_GT(score.frames(), 80u);
  std::printf(
      "gait2354, plates, chain kinematics at 100 Hz through each filter, %zu frames "
      "(N m RMS, r / l; qdd noise from 0.1 deg):\n",
      score.frames());
  const double sigma = 0.1 * M_PI / 180;
  std::vector<double> worst(filters.size(), 0.0), qdd_noise(filters.size());
  for (size_t c = 0; c < filters.size(); ++c) {
    for (size_t j = 0; j < kLegJoints.size(); ++j) worst[c] = std::max(worst[c], score.rms(c, j));
    qdd_noise[c] = sigma * filters[c]->kernel(2).norm();
    std::printf(
        "  %-30s %3.0f ms: hip %5.2f / %5.2f  knee %5.2f / %5.2f  ankle %5.2f / %5.2f"
        "  qdd noise %.2f rad/s^2\n",
        labels[c].c_str(), filters[c]->delay() * 1e3, score.rms(c, 0), score.rms(c, 3),
        score.rms(c, 1), score.rms(c, 4), score.rms(c, 2), score.rms(c, 5), qdd_noise[c]);
  }
  // ik_node's default: within 100 ms, every sagittal joint within 2 N m (issue 13 asks 4; the
  // former default misses it at the left hip), the best worst joint of the settings that pass no
  // more noise, with less than twice the former default's qdd noise (1.8x) and half the 50 ms
  // option's.
  EXPECT_LE(filters[0]->delay(), 0.1 + 1e-12);
  for (size_t j = 0; j < kLegJoints.size(); ++j) EXPECT_LT(score.rms(0, j), 2.0) << kLegJoints[j];
  EXPECT_GT(score.rms(1, 3), 4.0);
  for (size_t c = 1; c < filters.size(); ++c) {
    if (qdd_noise[c] <= qdd_noise[0]) {
      EXPECT_LT(worst[0], worst[c] + 0.1) << labels[c];
    }
  }
  EXPECT_LT(qdd_noise[0], 2.0 * qdd_noise[1]);
  EXPECT_LT(qdd_noise[0], 0.5 * qdd_noise.back());
}

TEST(RootTranslation, WithThePlatesTheKinematicsFilterIsWhatStays) {
  // ID with the plates on the chain's kinematics (root translations through the same filter as
  // the rest): ik_node's local polynomial against a centred one and OpenSimRT's 6 Hz low-pass +
  // spline (filter::LowPassSmoothFilter; ik_node's default, config/pipeline.yaml: memory 19,
  // delay 6 at 60 Hz), all at 60 Hz, against OpenSim's ID.
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial);
  const Model& m = *walk.model;
  const int n = static_cast<int>(m.coordinates().size());
  rtmsk::filter::LocalPolynomialFilter::Parameters centred = chainFilterParameters(n);
  centred.delay = 9;
  // OpenSimRT's filter over the same 0.35 s span at 60 Hz (memory 21), 6 Hz cutoff, delay 8.
  const rtmsk::filter::LowPassSmoothFilter::Parameters lowpass{n, 60.0, 21, 6.0, 8};
  std::vector<std::unique_ptr<rtmsk::filter::WindowedKernelFilter>> filters;
  filters.push_back(
      std::make_unique<rtmsk::filter::LocalPolynomialFilter>(chainFilterParameters(n)));
  filters.push_back(std::make_unique<rtmsk::filter::LocalPolynomialFilter>(centred));
  filters.push_back(std::make_unique<rtmsk::filter::LowPassSmoothFilter>(lowpass));
  const rtmsk::filter::LowPassSmoothFilter::Parameters chain{n, 60.0, 19, 6.0, 6};
  filters.push_back(std::make_unique<rtmsk::filter::LowPassSmoothFilter>(chain));
  const char* labels[] = {
      "local polynomial (19 / 4, delay 6: 100 ms)", "centred (19 / 4, delay 9: 150 ms)",
      "6 Hz lowpass_smooth (21, delay 8: 133 ms)", "ik_node's 6 Hz (19, delay 6: 100 ms)"};
  IdScore score(walk, trial, static_cast<int>(filters.size()), kLegJoints);
  scorePlatesThroughFilters(walk, trial, filters, score, false);
  ASSERT_GT(score.frames(), 45u);
  std::printf("gait2354, plates, chain kinematics through each filter, %zu frames:\n",
              score.frames());
  score.print(labels);
  // Bounds from this trial: the local polynomial leaves the left hip above issue 13's 4 N m, the
  // 6 Hz ones are within 1.5 N m everywhere (ik_node's: 1.5 / 1.4 hip, 1.3 / 1.2 knee).
  EXPECT_GT(score.rms(0, 3), 4.0);
  for (size_t j = 0; j < kLegJoints.size(); ++j) {
    EXPECT_LT(score.rms(1, j), 2.0) << kLegJoints[j];
    EXPECT_LT(score.rms(2, j), 1.5) << kLegJoints[j];
    EXPECT_LT(score.rms(3, j), 1.6) << kLegJoints[j];
  }
}

namespace {

/// What the insole simulator streams for the Gait2354 trial (sim::InsoleSynthesizer, 100 Hz,
/// trial time), ideal or through its realistic error model (sim::InsoleErrorModel, the
/// `realistic` mode's defaults: config/insole_sim.yaml; `layout_only`: without the sensors'
/// lag and gains, so that only the COP from the 16 sensor sites and the noise are left).
struct InsoleTrack {
  rtmsk::sim::InsoleSynthesisConfig config;
  std::vector<rtmsk::sim::InsoleSynthSample> samples;
};

InsoleTrack insoleTrack(bool realistic, bool layout_only = false) {
  InsoleTrack track;
  track.config.external_loads_file =
      rtmsk::io::dataFile(std::string(kGait2354) + "subject01_walk1_grf.xml");
  track.config.kinematics_file =
      rtmsk::io::dataFile(std::string(kGait2354) + "OutputReference/subject01_walk1_ik.mot");
  track.config.model_file = rtmsk::io::dataFile(gait2354Trial().model);
  rtmsk::sim::InsoleSynthesizer synth(track.config);
  track.samples = synth.samples();
  if (realistic) {
    rtmsk::sim::InsoleErrorConfig e;
    if (layout_only) {
      e.tau_rise_s = e.tau_fall_s = 0.0;
      e.gain_min = e.gain_max = 1.0;
    }
    e.sensor_area_cm2 = track.config.sensor_area_cm2;
    e.min_force_n = track.config.min_force_n;
    rtmsk::sim::applyInsoleErrors(e, rtmsk::sim::InsoleSynthesizer::sensorSites(),
                                  track.config.rate_hz, track.samples);
  }
  return track;
}

/// `track` through id_node's ~insole_filter (filter::InsoleSmoother with config/pipeline.yaml's
/// insole_filter_window 11, delay 3 at 100 Hz; force and normalised COP), each output stamped
/// with the instant it refers to (as id_node stamps it) or, `at_instant` false, with the newest
/// raw sample's stamp (the filter's delay left in).
InsoleTrack smoothed(const InsoleTrack& track, bool at_instant = true) {
  InsoleTrack out;
  out.config = track.config;
  rtmsk::filter::InsoleSmootherOptions o;
  o.rate_hz = track.config.rate_hz;
  o.window = 11;
  o.delay = 3;
  o.min_force = 20.0;
  rtmsk::filter::InsoleSmoother side[2] = {rtmsk::filter::InsoleSmoother(o),
                                           rtmsk::filter::InsoleSmoother(o)};
  for (const auto& in : track.samples) {
    rtmsk::sim::InsoleSynthSample s = in;
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      auto& f = k == 0 ? s.frame.left : s.frame.right;
      const Eigen::Vector2d cop(f.cop_normalised[0], f.cop_normalised[1]);
      ok = side[k].push(in.frame.time, f.total_force_n, cop) == rtmsk::filter::FilterStatus::kOk &&
           ok;
      const auto& y = side[k].output();
      f.total_force_n = y.force;
      f.cop_normalised = {y.cop.x(), y.cop.y()};
      s.frame.time = at_instant ? y.t : in.frame.time;
    }
    if (ok) out.samples.push_back(s);
  }
  return out;
}

/// The feet as id_node sees them at t on the chain's pose: the nearest sample's normal force
/// at its COP on the posed insole (X_GI = X_GB X_BI, insole_sim's offsets, OpenSim body axes ->
/// insole axes x forward, y left, z up), loaded insoles only (id_node's insole_min_force 20 N).
std::vector<FootContact> insoleFeet(const InsoleTrack& track, const Model& m, const SimTK::State& s,
                                    double t) {
  const auto& samples = track.samples;
  size_t k = 0;
  while (k + 1 < samples.size() &&
         std::fabs(samples[k + 1].frame.time - t) < std::fabs(samples[k].frame.time - t))
    ++k;
  const SimTK::Rotation R_BI(SimTK::Mat33(1, 0, 0, 0, 0, 1, 0, -1, 0), true);
  std::vector<FootContact> feet;
  for (int side = 0; side < 2; ++side) {  // 0 left, 1 right (InsoleSynthesisConfig::body)
    const auto kind =
        side == 0 ? rtmsk::sensors::InsoleSide::kLeft : rtmsk::sensors::InsoleSide::kRight;
    const rtmsk::sensors::InsoleSample& in = samples[k].frame.side(kind);
    if (!(in.total_force_n >= 20.0)) continue;
    const auto p =
        rtmsk::sensors::copToInsoleFrame(kind, in.cop_normalised, track.config.size[side]);
    const auto& o = track.config.offset[side];
    const SimTK::Transform X_BI(R_BI, Vec3(o[0], o[1], o[2]));
    const int body = m.findBody(track.config.body[side]);
    feet.push_back({body, in.total_force_n, m.bodyPose(s, body) * (X_BI * Vec3(p.x, p.y, p.z))});
  }
  return feet;
}

/// The live chain offline for the insole splits: the chain's kinematics and the pelvis
/// accelerometer through ik_node's default filter (the 6 Hz lowpass_smooth of
/// config/pipeline.yaml: memory 19, delay 6 at 60 Hz), every split of `splits` on every track of
/// `tracks` (case track * splits.size() + split).
void scoreInsoleSplits(const Walk& walk, const Trial& trial, const std::vector<InsoleTrack>& tracks,
                       const std::vector<rtmsk::id::SplitOptions>& splits, IdScore& score) {
  const int n = static_cast<int>(walk.model->coordinates().size());
  rtmsk::filter::LowPassSmoothFilter coordinates({n, 60.0, 19, 6.0, 6}),
      accelerometer({3, 60.0, 19, 6.0, 6});
  const Walk chain = chainWalk(trial, walk, &coordinates);
  const size_t k = splits.size();
  forEachChainFrame(
      walk, chain, score,
      [&](const ChainFrame& f) {
        for (size_t r = 0; r < tracks.size(); ++r) {
          const std::vector<FootContact> feet = insoleFeet(tracks[r], *walk.model, *f.s_chain, f.t);
          for (size_t c = 0; c < k; ++c)
            score.shear(static_cast<int>(k * r + c), f.q, f.qd, f.qdd_acc, feet, nullptr,
                        splits[c]);
        }
      },
      &accelerometer);
}

}  // namespace

TEST(InsoleSplit, TheWholeBodyCopSharesTheLoadOfMisreadingInsoles) {
  // The live chain offline (chain kinematics through ik_node's default filter, the 6 Hz
  // lowpass_smooth of config/pipeline.yaml: memory 19, delay 6 at 60 Hz; pelvis accelerometer
  // root through the same filter; estimated shear) with the insole simulator's ideal and
  // realistic insoles, split by the normal forces' ratio at the
  // insoles' COPs with the reactions pointing at the mass centre (the published rule), by the
  // whole-body COP (SplitShares::Moment) with the reactions pointing at the pivot 0.2 m above
  // it but no COP shift, and with the defaults (SplitOptions{}: shift 0.5), against OpenSim's
  // force-plate ID.
  using rtmsk::id::SplitOptions;
  SplitOptions moment;
  moment.cop_shift = 0.0;
  const std::vector<SplitOptions> splits{normalsSplit(), moment, SplitOptions{}};
  enum { kIdealNormals, kIdealMoment, kIdealDefault, kRealNormals, kRealMoment, kRealDefault };
  const char* labels[] = {"ideal, normals' ratio",        "ideal, whole-body COP",
                          "ideal, COP shift 0.5",         "realistic, normals' ratio",
                          "realistic, whole-body COP",    "realistic, COP shift 0.5",
                          "sensor layout only, normals",  "sensor layout only, whole-body COP",
                          "sensor layout only, shift 0.5"};
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial);
  IdScore score(walk, trial, 9, kLegJoints);
  scoreInsoleSplits(walk, trial, {insoleTrack(false), insoleTrack(true), insoleTrack(true, true)},
                    splits, score);
  ASSERT_GT(score.frames(), 50u);
  std::printf("gait2354, chain kinematics + accelerometer, simulated insoles, %zu frames:\n",
              score.frames());
  score.print(labels);
  // Ideal insoles: issue 13's targets (hip and knee <= 15 N m, ankle <= 8). Realistic ones:
  // the split no longer follows their misread normal forces (hip and knee at most half the
  // published rule's error) and their COPs are corrected partly (ankle below the rule's).
  const double ideal_bound[] = {15.0, 15.0, 8.0}, real_bound[] = {20.0, 13.5, 13.5};
  for (size_t j = 0; j < kLegJoints.size(); ++j) {
    const std::string& name = kLegJoints[j];
    EXPECT_LT(score.rms(kIdealDefault, j), ideal_bound[j % 3]) << name;
    EXPECT_LT(score.rms(kIdealMoment, j), ideal_bound[j % 3]) << name;
    EXPECT_LT(score.rms(kRealDefault, j), real_bound[j % 3]) << name;
    EXPECT_LT(score.rms(kRealDefault, j), (j % 3 == 2 ? 1.0 : 0.5) * score.rms(kRealNormals, j))
        << name;
  }
}

TEST(InsoleSplit, TheInsoleFilterKeepsTheTorquesWhenStampedAtItsInstant) {
  // id_node's ~insole_filter (the published chain's low-pass of force and COP, 30 ms delay) on
  // the same frames: each output is paired with the kinematics of the instant it refers to, so
  // the filter changes the torques little; paired by arrival instead, the 30 ms it lags shows.
  // (It is off by default: on the simulated insoles it changes no joint by more than 0.4 N m,
  // and it adds its delay to the wait for the ground reactions: README "Ground reactions".)
  const char* labels[] = {"ideal",     "ideal, filtered",     "ideal, filtered, lagging",
                          "realistic", "realistic, filtered", "realistic, filtered, lagging"};
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial);
  IdScore score(walk, trial, 6, kLegJoints);
  std::vector<InsoleTrack> tracks;
  for (bool realistic : {false, true}) {
    tracks.push_back(insoleTrack(realistic));
    tracks.push_back(smoothed(tracks.back()));
    tracks.push_back(smoothed(tracks[tracks.size() - 2], false));
  }
  scoreInsoleSplits(walk, trial, tracks, {rtmsk::id::SplitOptions{}}, score);
  ASSERT_GT(score.frames(), 50u);
  std::printf("gait2354, the insole filter, %zu frames:\n", score.frames());
  score.print(labels);
  for (int r = 0; r < 2; ++r) {
    double lag_worst = 0.0;
    for (size_t j = 0; j < kLegJoints.size(); ++j) {
      EXPECT_NEAR(score.rms(3 * r + 1, j), score.rms(3 * r, j), 0.5) << labels[3 * r] << j;
      lag_worst = std::max(lag_worst, score.rms(3 * r + 2, j) - score.rms(3 * r + 1, j));
    }
    EXPECT_GT(lag_worst, 1.5) << labels[3 * r];
  }
}

TEST(InsoleSplit, PivotAndShiftSweep) {
  // The defaults' neighbourhood on the same frames as above: the pivot height at the default
  // shift, the COP shift at the default pivot, and the split without direction guesses.
  using rtmsk::id::SplitOptions;
  std::vector<SplitOptions> options;
  std::vector<std::string> names;
  for (double h : {0.0, 0.1, 0.2, 0.3, 0.5}) {
    options.emplace_back();
    options.back().pivot_height = h;
    names.push_back("pivot " + std::to_string(h).substr(0, 4) + " m, shift 0.5");
  }
  for (double shift : {0.0, 0.25, 0.75, 1.0}) {
    options.emplace_back();
    options.back().cop_shift = shift;
    names.push_back("pivot 0.2 m, shift " + std::to_string(shift).substr(0, 4));
  }
  options.emplace_back();
  options.back().min_pivot_height = 1e3;  // no COP below the pivot by that much
  names.push_back("defaults without direction guesses");
  const Trial& trial = gait2354Trial();
  const Walk walk = loadWalk(trial);
  const int k = static_cast<int>(options.size());
  IdScore score(walk, trial, 2 * k, kLegJoints);
  scoreInsoleSplits(walk, trial, {insoleTrack(false), insoleTrack(true)}, options, score);
  std::vector<std::string> labels;
  for (const char* insoles : {"ideal, ", "realistic, "})
    for (const std::string& name : names) labels.push_back(insoles + name);
  std::vector<const char*> label_ptrs;
  for (const std::string& l : labels) label_ptrs.push_back(l.c_str());
  std::printf("gait2354, the defaults' neighbourhood, %zu frames:\n", score.frames());
  score.print(label_ptrs.data());
  // The pivot above the mass centre beats the plain pendulum at both hips, for both insoles.
  for (int r = 0; r < 2; ++r)
    for (size_t j : {0u, 3u}) EXPECT_LT(score.rms(k * r + 2, j), score.rms(k * r + 0, j)) << r << j;
}
