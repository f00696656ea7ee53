// InverseDynamics per-frame solver: input checks, and physics an independent derivation gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <random>

#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/io/data_path.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counts heap allocations so the test can report what a solve() costs.
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using rtmsk::id::ExternalWrench;
using rtmsk::id::InverseDynamics;
using rtmsk::id::Status;
using rtmsk::model::Model;

std::shared_ptr<const Model> gait2392() {
  return Model::load(
      rtmsk::io::dataFile("opensim-models/Models/Gait2392_Simbody/gait2392_thelen2003muscle.osim"));
}

double totalMass(const Model& m) {
  double sum = 0;
  for (const auto& b : m.bodies()) sum += b.mass;
  return sum;
}

TEST(IdSolver, RejectsWrongSizesAndNonFiniteInput) {
  InverseDynamics id(gait2392());
  const size_t n = id.model().coordinates().size();
  std::vector<double> q(n, 0), qd(n, 0), qdd(n, 0), tau(n, 0);
  EXPECT_EQ(id.solve(q, qd, qdd, {}, tau), Status::Ok);
  std::vector<double> short_q(n - 1, 0);
  EXPECT_EQ(id.solve(short_q, qd, qdd, {}, tau), Status::Rejected);
  qdd[3] = std::nan("");
  EXPECT_EQ(id.solve(q, qd, qdd, {}, tau), Status::Rejected);
  qdd[3] = 0;
  ExternalWrench bad;
  bad.body = 999;
  EXPECT_EQ(id.solve(q, qd, qdd, {bad}, tau), Status::Rejected);
}

// Standing still: the vertical pelvis force carries the whole weight; a vertical wrench of the
// same size at the whole-body mass centre cancels every generalized force.
TEST(IdSolver, StaticBalanceOfTheWholeBody) {
  auto model = gait2392();
  InverseDynamics id(model);
  const size_t n = model->coordinates().size();
  std::vector<double> q(n, 0), qd(n, 0), qdd(n, 0), tau(n, 0);
  for (size_t i = 0; i < n; ++i) q[i] = model->coordinates()[i].default_value;
  ASSERT_EQ(id.solve(q, qd, qdd, {}, tau), Status::Ok);
  const double weight = totalMass(*model) * 9.80665;
  const int ty = model->findCoordinate("pelvis_ty");
  std::printf("pelvis_ty_force %.6f N, weight %.6f N\n", tau[ty], weight);
  EXPECT_NEAR(tau[ty], weight, 1e-9 * weight);

  SimTK::State s = model->defaultState();
  model->setQRaw(s, q);
  model->system().realize(s, SimTK::Stage::Position);
  SimTK::Vec3 com(0);
  for (size_t b = 1; b < model->bodies().size(); ++b)
    com += model->bodies()[b].mass *
           model->stationPosition(s, static_cast<int>(b), model->bodies()[b].mass_center);
  com /= totalMass(*model);
  ExternalWrench support;
  support.body = model->findBody("pelvis");
  support.point = com;
  support.force = SimTK::Vec3(0, weight, 0);
  ASSERT_EQ(id.solve(q, qd, qdd, {support}, tau), Status::Ok);
  for (int i : {0, 1, 2, 3, 4, 5}) EXPECT_NEAR(tau[i], 0.0, 1e-9 * weight) << i;
}

TEST(IdSolver, ReportsHeapAllocationsPerSolve) {
  auto model = gait2392();
  InverseDynamics id(model);
  const size_t n = model->coordinates().size();
  std::vector<double> q(n, 0.1), qd(n, 0.2), qdd(n, 0.3), tau(n, 0);
  std::vector<ExternalWrench> w(2);
  w[0].body = model->findBody("calcn_r");
  w[1].body = model->findBody("calcn_l");
  ASSERT_EQ(id.solve(q, qd, qdd, w, tau), Status::Ok);
  const long before = g_allocations.load();
  for (int k = 0; k < 10; ++k) ASSERT_EQ(id.solve(q, qd, qdd, w, tau), Status::Ok);
  const long per_solve = (g_allocations.load() - before) / 10;
  std::printf("heap allocations per solve(): %ld (recursive pass: %s)\n", per_solve,
              id.usesRecursivePass() ? "yes" : "no");
  ASSERT_TRUE(id.usesRecursivePass()) << id.simbodyReason();
  EXPECT_EQ(per_solve, 0);
}

// rtmsk's recursive Newton-Euler pass against Simbody's residual-force pass (the path validated
// against OpenSim's ID outputs) on random states and wrenches, for every model in the data.
TEST(IdSolver, RecursivePassEqualsSimbodyOnEveryModel) {
  namespace fs = std::filesystem;
  const fs::path root = rtmsk::io::dataFile("opensim-models");
  std::vector<fs::path> files;
  for (const fs::path& dir : {root, fs::path(rtmsk::io::dataFile("opensim-core"))})
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".osim") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u) << "models under RTMSK_DATA";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int fast = 0;
  for (const fs::path& f : files) {
    std::shared_ptr<const Model> model;
    try {
      model = Model::load(f.string());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
      continue;
    }
    InverseDynamics mine(model), simbody(model, rtmsk::id::Engine::Simbody);
    if (!mine.usesRecursivePass()) {
      std::printf("%-60s Simbody path: %s\n", f.filename().c_str(), mine.simbodyReason().c_str());
      continue;
    }
    ++fast;
    const auto& coords = model->coordinates();
    const size_t n = coords.size();
    const int nb = static_cast<int>(model->bodies().size());
    double worst = 0, scale = 1;
    size_t worst_coord = 0;
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> q(n), qd(n), qdd(n), t1(n), t2(n);
      for (size_t i = 0; i < n; ++i) {
        const auto& c = coords[i];
        // Within the coordinate's range, at most +-2 (rad or m: some files give +-50 m).
        const double lo = std::max(c.range_min, -2.0), hi = std::min(c.range_max, 2.0);
        q[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
        qd[i] = 3 * u(rng);
        qdd[i] = 20 * u(rng);
      }
      std::vector<ExternalWrench> w(2);
      for (auto& x : w) {
        x.body = 1 + static_cast<int>((u(rng) + 1) * 0.5 * (nb - 2));
        x.force = SimTK::Vec3(100 * u(rng), 500 * u(rng), 100 * u(rng));
        x.point = SimTK::Vec3(u(rng), u(rng), u(rng));
        x.torque = SimTK::Vec3(10 * u(rng), 10 * u(rng), 10 * u(rng));
      }
      ASSERT_EQ(mine.solve(q, qd, qdd, w, t1), Status::Ok);
      ASSERT_EQ(simbody.solve(q, qd, qdd, w, t2), Status::Ok);
      for (size_t i = 0; i < n; ++i) {
        if (std::abs(t1[i] - t2[i]) > worst) {
          worst = std::abs(t1[i] - t2[i]);
          worst_coord = i;
        }
        scale = std::max(scale, std::abs(t2[i]));
      }
    }
    std::printf("%-40s max |tau - Simbody| %.3g at %s (largest tau %.3g)\n", f.filename().c_str(),
                worst, coords[worst_coord].name.c_str(), scale);
    EXPECT_LE(worst, 1e-9 * scale) << f;
  }
  EXPECT_GE(fast, 20);
}

// Forward dynamics through the same pass inverts solve(): the generalized forces of a random
// motion give that motion's accelerations back.
TEST(IdSolver, AccelerationsInvertSolve) {
  auto model = gait2392();
  InverseDynamics id(model);
  const size_t n = model->coordinates().size();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> q(n), qd(n), qdd(n), tau(n), back(n);
  for (size_t i = 0; i < n; ++i) {
    q[i] = 0.3 * u(rng);
    qd[i] = u(rng);
    qdd[i] = 5 * u(rng);
  }
  std::vector<ExternalWrench> w(1);
  w[0].body = model->findBody("calcn_r");
  w[0].force = SimTK::Vec3(30, 600, -20);
  w[0].point = SimTK::Vec3(0.2, 0.0, 0.1);
  ASSERT_EQ(id.solve(q, qd, qdd, w, tau), Status::Ok);
  ASSERT_EQ(id.accelerations(q, qd, w, tau, back), Status::Ok);
  double worst = 0;
  for (size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(back[i] - qdd[i]));
  std::printf("forward dynamics round trip: max |qdd - qdd'| %.3g\n", worst);
  EXPECT_LT(worst, 1e-8);
}

}  // namespace
