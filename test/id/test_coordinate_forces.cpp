// Passive coordinate forces applied by ID (and so by SO), against OpenSim's definitions: the
// expected values are worked by hand from the .osim properties (OpenSim's units: N m per
// degree, degrees), not computed by rtmsk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/io/data_path.h"

namespace {

using rtmsk::id::CoordinateForces;
using rtmsk::id::InverseDynamics;
using rtmsk::model::Model;

constexpr double kDeg = M_PI / 180.0;

std::shared_ptr<const Model> springModel() {
  // OpenSim's testModelWithPassiveForces model: AnkleLimitSpringDamper on ankle_angle_r,
  // upper 5 deg at 30 N m/deg, lower -90 deg at 1 N m/deg, transition 2 deg, damping
  // 0.01 N m/(deg/s).
  return Model::load(rtmsk::io::dataFile(
      "opensim-core/Applications/Analyze/tests/resources/subject01_adjusted_spring.osim"));
}

TEST(CoordinateForces, CoordinateLimitForceAsOpenSimDefinesIt) {
  auto model = springModel();
  CoordinateForces forces(*model);
  ASSERT_EQ(forces.forces().size(), 1u);
  const auto& f = forces.forces()[0];
  EXPECT_EQ(f.name, "AnkleLimitSpringDamper");
  EXPECT_EQ(f.coordinate, model->findCoordinate("ankle_angle_r"));
  auto F = [&](double q_deg, double qd_rad) {
    return CoordinateForces::generalizedForce(f, q_deg * kDeg, qd_rad);
  };
  EXPECT_NEAR(F(0, 0), 0.0, 1e-12);             // inside the range
  EXPECT_NEAR(F(10, 0), -30.0 * 5, 1e-9);       // 5 deg past the upper limit, full stiffness
  EXPECT_NEAR(F(-95, 0), 1.0 * 5, 1e-9);        // 5 deg below the lower limit
  EXPECT_NEAR(F(6, 0), -30.0 * 1 * 0.5, 1e-9);  // mid-transition: the quintic step is 1/2
  EXPECT_NEAR(F(4, 5.0), 0.0, 1e-12);           // no damping inside the range
  EXPECT_NEAR(F(10, 1.0) - F(10, 0), -0.01 / kDeg, 1e-9);  // damping 0.01 N m per deg/s
}

TEST(CoordinateForces, SpringGeneralizedForceFormula) {
  CoordinateForces::Force f;
  f.type = "SpringGeneralizedForce";
  f.stiffness = 2;
  f.rest_length = 0.1;
  f.viscosity = 0.5;
  EXPECT_NEAR(CoordinateForces::generalizedForce(f, 0.3, 1.0), -2 * 0.2 - 0.5, 1e-12);
}

// ID applies the limit force on its coordinate only; forces_to_exclude removes it.
TEST(CoordinateForces, InverseDynamicsAppliesAndExcludesThem) {
  auto model = springModel();
  InverseDynamics with(model), without(model);
  EXPECT_EQ(without.excludeForces({"AnkleLimitSpringDamper"}), 1);
  EXPECT_TRUE(without.coordinateForces().empty());
  const size_t n = model->coordinates().size();
  std::vector<double> q(n, 0.0), qd(n, 0.3), qdd(n, 1.0), a(n), b(n);
  const int ankle = model->findCoordinate("ankle_angle_r");
  q[ankle] = 12 * kDeg;  // 7 deg past the upper limit
  ASSERT_EQ(with.solve(q, qd, qdd, {}, a), rtmsk::id::Status::Ok);
  ASSERT_EQ(without.solve(q, qd, qdd, {}, b), rtmsk::id::Status::Ok);
  for (size_t i = 0; i < n; ++i) {
    if (static_cast<int>(i) == ankle) continue;
    EXPECT_NEAR(a[i], b[i], 1e-9) << model->coordinates()[i].name;
  }
  // The spring pushes back with 30 N m/deg * 7 deg plus damping; the actuators need that much
  // less (more positive) torque.
  const double spring = -30.0 * 7 - 0.01 / kDeg * 0.3;
  std::printf("ankle_angle_r: ID %.4f N m with the limit force, %.4f without (force %.4f)\n",
              a[ankle], b[ankle], spring);
  EXPECT_NEAR(a[ankle] - b[ankle], -spring, 1e-9);
}

}  // namespace
