// Insole wrenches for ID (id/insole_loads.h): direction modes, the swing threshold, and the
// estimated shear carrying the whole-body total.
#include <gtest/gtest.h>

#include <cmath>

#include "rtmsk/id/insole_loads.h"
#include "rtmsk/io/data_path.h"

namespace {

using rtmsk::id::ExternalWrench;
using rtmsk::id::GrfDirection;
using rtmsk::id::GrfShear;
using rtmsk::id::InsoleLoadOptions;
using rtmsk::id::InsoleLoads;
using rtmsk::id::InsoleReading;
using rtmsk::id::Status;
using SimTK::Vec3;

std::shared_ptr<const rtmsk::model::Model> gait2354() {
  return rtmsk::model::Model::load(rtmsk::io::dataFile(
      "opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_simbody.osim"));
}

// Insole axes (x forward, y left, z up) in OpenSim ground (x forward, y up, z right), tilted
// by `pitch` about the insole's y axis (toes down for a positive pitch).
SimTK::Transform insolePose(const Vec3& origin, double pitch) {
  const SimTK::Rotation R_GI(SimTK::Mat33(1, 0, 0, 0, 0, 1, 0, -1, 0), true);
  return SimTK::Transform(R_GI * SimTK::Rotation(pitch, SimTK::YAxis), origin);
}

TEST(InsoleLoads, ParsesTheModesAndNamesABadValue) {
  EXPECT_EQ(rtmsk::id::parseGrfDirection("ground"), GrfDirection::Ground);
  EXPECT_EQ(rtmsk::id::parseGrfDirection("foot"), GrfDirection::Foot);
  EXPECT_EQ(rtmsk::id::parseGrfShear("none"), GrfShear::None);
  EXPECT_EQ(rtmsk::id::parseGrfShear("estimated"), GrfShear::Estimated);
  try {
    rtmsk::id::parseGrfDirection("up");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'up'"), std::string::npos);
  }
  EXPECT_THROW(rtmsk::id::parseGrfShear("yes"), std::invalid_argument);
  EXPECT_EQ(rtmsk::id::parseGrfSplit("moment"), rtmsk::id::SplitShares::Moment);
  EXPECT_EQ(rtmsk::id::parseGrfSplit("normals"), rtmsk::id::SplitShares::Normals);
  EXPECT_THROW(rtmsk::id::parseGrfSplit("ratio"), std::invalid_argument);
}

TEST(InsoleLoads, DirectionGroundOrFootAndTheSwingThreshold) {
  const auto model = gait2354();
  const size_t n = model->coordinates().size();
  const std::vector<double> zeros(n, 0.0);
  InsoleLoadOptions o;
  o.shear = GrfShear::None;
  o.direction = GrfDirection::Ground;
  InsoleReading r;
  r.body = model->findBody("calcn_r");
  r.valid = true;
  r.normal_force = 600;
  r.X_GI = insolePose(Vec3(0.5, 0.01, 0.1), 0.3);
  r.p_IC = Vec3(0.05, 0.01, 0);
  InsoleReading swing = r;
  swing.body = model->findBody("calcn_l");
  swing.normal_force = 12;  // below min_force (20 N)
  InsoleReading missing = r;
  missing.valid = false;
  std::vector<ExternalWrench> out;
  InsoleLoads ground(model, o);
  ASSERT_EQ(ground.assemble(zeros, zeros, zeros, {r, swing, missing}, out), Status::Ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].body, r.body);
  EXPECT_NEAR((out[0].force - Vec3(0, 600, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((out[0].point - r.X_GI * r.p_IC).norm(), 0, 1e-12);
  o.direction = GrfDirection::Foot;
  InsoleLoads foot(model, o);
  ASSERT_EQ(foot.assemble(zeros, zeros, zeros, {r}, out), Status::Ok);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].force - 600 * (r.X_GI.R() * Vec3(0, 0, 1))).norm(), 0, 1e-12);
  EXPECT_GT(std::fabs(out[0].force[0]), 100.0);  // tilted with the foot
}

TEST(InsoleLoads, EstimatedShearCarriesTheWholeBodyTotal) {
  const auto model = gait2354();
  const size_t n = model->coordinates().size();
  std::vector<double> q(n, 0.0), qd(n, 0.0), qdd(n, 0.0);
  qdd[model->findCoordinate("pelvis_tx")] = 1.5;  // accelerating forwards
  qdd[model->findCoordinate("pelvis_ty")] = 2.0;
  InsoleLoadOptions o;  // defaults: ground, estimated; split by the normals' ratio first
  o.split.shares = rtmsk::id::SplitShares::Normals;
  InsoleLoads loads(model, o);
  InsoleReading right, left;
  right.body = model->findBody("calcn_r");
  left.body = model->findBody("calcn_l");
  right.valid = left.valid = true;
  right.normal_force = 300;
  left.normal_force = 500;
  right.X_GI = insolePose(Vec3(-0.2, 0, 0.1), 0);
  left.X_GI = insolePose(Vec3(0.3, 0, -0.1), 0);
  std::vector<ExternalWrench> out;
  ASSERT_EQ(loads.assemble(q, qd, qdd, {right, left}, out), Status::Ok);
  ASSERT_EQ(out.size(), 2u);
  rtmsk::id::WholeBodyDynamics whole(model);
  rtmsk::id::GroundWrench total;
  ASSERT_EQ(whole.compute(q, qd, qdd, total), Status::Ok);
  const rtmsk::id::GroundWrench sum = rtmsk::id::totalOf(out);
  EXPECT_NEAR((sum.force - total.force).norm(), 0, 1e-9);
  EXPECT_NEAR(sum.force[0], whole.totalMass() * 1.5, 1e-9);
  EXPECT_NEAR(sum.force[1], whole.totalMass() * (9.80665 + 2.0), 1e-9);
  EXPECT_NEAR(out[0].force[1] / out[1].force[1], 300.0 / 500.0, 1e-12);
  // The whole-body COP split with the whole COP residual moved: the feet's forces then give the
  // total moment as well (every component: the free moment takes the vertical one).
  o.split = rtmsk::id::SplitOptions{};
  o.split.cop_shift = 1.0;
  o.split.max_cop_shift = 10.0;
  InsoleLoads balanced(model, o);
  ASSERT_EQ(balanced.assemble(q, qd, qdd, {right, left}, out), Status::Ok);
  const rtmsk::id::GroundWrench all = rtmsk::id::totalOf(out);
  EXPECT_NEAR((all.force - total.force).norm(), 0, 1e-9);
  EXPECT_NEAR((all.moment - total.moment).norm(), 0, 1e-9);
  q[3] = std::nan("");
  EXPECT_EQ(loads.assemble(q, qd, qdd, {right, left}, out), Status::Rejected);
  EXPECT_EQ(balanced.assemble(q, qd, qdd, {right, left}, out), Status::Rejected);
}

}  // namespace
