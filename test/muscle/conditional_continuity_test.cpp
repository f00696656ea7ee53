// Lengths across ConditionalPathPoint switches (gait2392: semimem/semiten/grac/gastrocnemii/
// quadriceps on knee_angle_*, iliacus/psoas on hip_flexion_*). OpenSim's path has the point
// while range_min <= q <= range_max, so its length jumps at a switch by exactly the detour the
// point makes off the straight line between its neighbours:
//   J = |a - p| + |p - b| - |a - b|.
// Per switch inside the coordinate's range the test sweeps q in small steps across it and checks
//  - away from the switch, step-to-step changes are |r| dq (r = -dL/dq from momentArms matches
//    the central difference), i.e. the length is continuous;
//  - at the switch our jump equals the geometric detour J (where J ~ 0, OpenSim's length is
//    continuous there and so is ours: the jump is then small compared with the step's |r| dq;
//    where J is not small, OpenSim's own length is discontinuous and ours jumps by the same J).
#include <Simbody.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rtmsk/io/data_path.h"
#include "rtmsk/io/xml.h"
#include "rtmsk/model/model.h"
#include "rtmsk/muscle/muscle_model.h"
#include "rtmsk/muscle/path.h"

namespace rtmsk::muscle {
namespace {

struct Switch {
  std::string muscle, point;
  size_t path = 0;
  int coordinate = -1;
  double at = 0;
};

TEST(ConditionalPathPoint, Gait2392LengthsAreContinuousWhereOpenSimsAre) {
  const auto model = model::Model::load(
      io::dataFile("opensim-models/Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim"));
  const model::Model& m = *model;
  std::vector<GeometryPath> paths;
  std::vector<Switch> switches;
  const auto* objects = m.document().object().child("ForceSet")->child("objects");
  for (const auto& e : objects->children) {
    if (!isMuscleClass(e.tag)) continue;
    paths.push_back(GeometryPath::read(e, m));
    const auto* set = e.child("GeometryPath")->child("PathPointSet")->child("objects");
    for (const auto& p : set->children) {
      if (p.tag != "ConditionalPathPoint") continue;
      std::string coord = p.getString("socket_coordinate");
      coord = coord.substr(coord.find_last_of('/') + 1);
      const int c = m.findCoordinate(coord);
      ASSERT_GE(c, 0) << coord;
      const auto range = p.getDoubles("range");
      ASSERT_EQ(range.size(), 2u);
      for (double at : range) {
        const auto& ci = m.coordinates()[c];
        if (at <= ci.range_min || at >= ci.range_max) continue;  // never crossed in range
        switches.push_back({e.name(), p.name(), paths.size() - 1, c, at});
      }
    }
  }
  ASSERT_GE(switches.size(), 20u) << "gait2392 should have ~26 in-range switches";

  PathWorkspace ws(m);
  const size_t nc = m.coordinates().size();
  std::vector<double> q0;
  for (const auto& c : m.coordinates()) q0.push_back(c.default_value);
  SimTK::State s = m.defaultState();
  auto at = [&](int c, double v) -> SimTK::State& {
    std::vector<double> q = q0;
    q[c] = v;
    m.setQ(s, q);
    m.system().realize(s, SimTK::Stage::Position);
    return s;
  };
  const double step = 1e-4;
  int continuous = 0, discontinuous = 0;
  double worst_arm = 0, worst_jump_vs_geometry = 0, worst_continuous_ratio = 0;
  std::vector<double> r(nc);
  for (const auto& sw : switches) {
    const GeometryPath& path = paths[sw.path];
    // Sweep 20 steps either side; the switch lies inside the middle step.
    const int n = 40;
    std::vector<double> L(n + 1), arm(n + 1);
    const double start = sw.at - (n / 2 - 0.5) * step;
    for (int i = 0; i <= n; ++i) {
      at(sw.coordinate, start + i * step);
      L[i] = path.length(s, ws);
      path.momentArms(s, ws, r.data());
      arm[i] = r[sw.coordinate];
    }
    // Away from the switch: the steps follow the moment arm (trapezoid rule), and the arm
    // matches the central difference of the neighbouring lengths.
    const int k = n / 2 - 1;  // step k -> k+1 crosses sw.at
    double max_arm_err = 0, max_smooth_step = 0;
    for (int i = 1; i < n; ++i) {
      if (i == k || i == k + 1) continue;  // central difference spanning the switch
      const double fd = -(L[i + 1] - L[i - 1]) / (2 * step);
      max_arm_err = std::max(max_arm_err, std::fabs(arm[i] - fd));
    }
    for (int i = 0; i < n; ++i)
      if (i != k) max_smooth_step = std::max(max_smooth_step, std::fabs(L[i + 1] - L[i]));
    worst_arm = std::max(worst_arm, max_arm_err);
    // The switch step, minus what the moment arm accounts for.
    const double jump = std::fabs((L[k + 1] - L[k]) + 0.5 * (arm[k] + arm[k + 1]) * step);
    // Geometric detour of the point, from the path with the point (the side where it is on).
    std::vector<SimTK::Vec3> below, above;
    at(sw.coordinate, sw.at - 1e-9);
    path.pointsInGround(s, ws, below);
    at(sw.coordinate, sw.at + 1e-9);
    path.pointsInGround(s, ws, above);
    const auto& with = below.size() > above.size() ? below : above;
    const auto& without = below.size() > above.size() ? above : below;
    ASSERT_EQ(with.size(), without.size() + 1) << sw.muscle << " " << sw.point;
    size_t j = 0;
    while (j < without.size() && (with[j] - without[j]).norm() < 1e-6) ++j;
    ASSERT_GT(j, 0u);
    ASSERT_LT(j + 1, with.size());
    const double detour = (with[j] - with[j - 1]).norm() + (with[j + 1] - with[j]).norm() -
                          (with[j + 1] - with[j - 1]).norm();
    const double scale = std::max(max_smooth_step, 1e-9);
    std::printf(
        "%-10s %-14s %-15s switch at %+.5f: jump %.3e m (step's |r|dq %.2e m), geometric "
        "detour %.3e m, arm vs -dL/dq %.1e m -> %s\n",
        sw.muscle.c_str(), sw.point.c_str(), m.coordinates()[sw.coordinate].name.c_str(), sw.at,
        jump, max_smooth_step, detour, max_arm_err,
        detour < 0.1 * scale ? "continuous (as OpenSim)" : "discontinuous in OpenSim too");
    EXPECT_LT(max_arm_err, 1e-7) << sw.muscle;
    // Our jump is OpenSim's: the point's detour (to first order in the step).
    worst_jump_vs_geometry = std::max(worst_jump_vs_geometry, std::fabs(jump - detour));
    EXPECT_NEAR(jump, detour, 1e-8 + 1e-3 * detour) << sw.muscle << " " << sw.point;
    if (detour < 0.1 * scale) {
      ++continuous;
      worst_continuous_ratio = std::max(worst_continuous_ratio, jump / scale);
      EXPECT_LT(jump, 0.1 * scale) << sw.muscle << " " << sw.point;
    } else {
      ++discontinuous;
    }
  }
  std::printf(
      "%zu switches: %d continuous (worst jump / step change %.3g), %d discontinuous in "
      "OpenSim's geometry; worst |jump - detour| %.3g m; worst arm vs -dL/dq %.3g m\n",
      switches.size(), continuous, worst_continuous_ratio, discontinuous, worst_jump_vs_geometry,
      worst_arm);
}

}  // namespace
}  // namespace rtmsk::muscle
