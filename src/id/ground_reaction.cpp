#include "rtmsk/id/ground_reaction.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

namespace rtmsk::id {

struct WholeBodyDynamics::Impl {
  std::shared_ptr<const model::Model> model;
  SimTK::State state;
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;  // per mobilized body: angular, origin linear (ground)
  struct Mass {
    SimTK::MobilizedBodyIndex mobod;
    double m;
    SimTK::Vec3 p_Bc;     // mass centre in the body frame
    SimTK::Inertia I_Bc;  // central inertia, body axes
  };
  std::vector<Mass> masses;
  double total_mass = 0;
  SimTK::Vec3 mass_center{0};  // of the last compute(), ground
};

WholeBodyDynamics::WholeBodyDynamics(std::shared_ptr<const model::Model> model)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = std::move(model);
  impl_->state = impl_->model->defaultState();
  impl_->udot.resize(impl_->state.getNU());
  impl_->A_GB.resize(impl_->model->matter().getNumBodies());
  for (const model::BodyInfo& b : impl_->model->bodies()) {
    if (!(b.mass > 0) || b.mobod == SimTK::GroundIndex) continue;
    impl_->masses.push_back({b.mobod, b.mass, b.mass_center, b.inertia_about_com});
    impl_->total_mass += b.mass;
  }
}

WholeBodyDynamics::~WholeBodyDynamics() = default;

double WholeBodyDynamics::totalMass() const { return impl_->total_mass; }
const SimTK::Vec3& WholeBodyDynamics::massCenter() const { return impl_->mass_center; }

namespace {
bool finiteAll(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

Status WholeBodyDynamics::compute(const std::vector<double>& q, const std::vector<double>& qd,
                                  const std::vector<double>& qdd, GroundWrench& total) {
  const model::Model& model = *impl_->model;
  const auto& coords = model.coordinates();
  const size_t n = coords.size();
  if (q.size() != n || qd.size() != n || qdd.size() != n) return Status::Rejected;
  if (!finiteAll(q) || !finiteAll(qd) || !finiteAll(qdd)) return Status::Rejected;
  SimTK::State& s = impl_->state;
  model.setQRaw(s, q);
  model.setU(s, qd);
  model.system().realize(s, SimTK::Stage::Velocity);
  impl_->udot = 0;
  for (size_t k = 0; k < n; ++k) impl_->udot[coords[k].u_index] = qdd[k];
  const SimTK::SimbodyMatterSubsystem& matter = model.matter();
  matter.calcBodyAccelerationFromUDot(s, impl_->udot, impl_->A_GB);

  const SimTK::Vec3 g = model.gravity();
  SimTK::Vec3 F(0), M(0), mass_moment(0);
  for (const Impl::Mass& b : impl_->masses) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b.mobod);
    const SimTK::Transform& X_GB = mb.getBodyTransform(s);
    const SimTK::SpatialVec& V_GB = mb.getBodyVelocity(s);
    const SimTK::SpatialVec& A = impl_->A_GB[b.mobod];
    const SimTK::Vec3 r = X_GB.R() * b.p_Bc;  // origin -> mass centre, ground axes
    const SimTK::Vec3 c = X_GB.p() + r;
    const SimTK::Vec3& w = V_GB[0];
    const SimTK::Vec3& alpha = A[0];
    const SimTK::Vec3 a_c = A[1] + alpha % r + w % (w % r);
    const SimTK::Vec3 f = b.m * (a_c - g);
    // Central inertia in ground axes: I_G = R I_B R^T, applied as R (I_B (R^T x)).
    const SimTK::Vec3 Iw = X_GB.R() * (b.I_Bc * (~X_GB.R() * w));
    const SimTK::Vec3 Ia = X_GB.R() * (b.I_Bc * (~X_GB.R() * alpha));
    F += f;
    mass_moment += b.m * c;
    M += c % f + Ia + w % Iw;
  }
  total.force = F;
  impl_->mass_center = mass_moment / impl_->total_mass;
  total.moment = M;
  return Status::Ok;
}

bool wholeBodyCop(const GroundWrench& total, const SimTK::Vec3& up, double height,
                  double min_vertical, SimTK::Vec3& cop) {
  // c = c0 + height up with c0 horizontal and M - c x F parallel to up: the horizontal part of
  // M - height up x F equals F_v (c0 x up), so c0 = up x (M - height up x F) / F_v.
  const double vertical = ~up * total.force;
  if (!(vertical >= min_vertical) || !(vertical > 0)) return false;
  const SimTK::Vec3 c0 = up % (total.moment - height * (up % total.force)) / vertical;
  cop = c0 - (~up * c0) * up + height * up;
  return std::isfinite(cop[0]) && std::isfinite(cop[1]) && std::isfinite(cop[2]);
}

namespace {

constexpr int kMaxMomentFeet = 8;  // more loaded contacts than this: shares by the normals
using Shares = std::array<double, kMaxMomentFeet>;

SimTK::Vec3 horizontalOf(const SimTK::Vec3& v, const SimTK::Vec3& up) { return v - (~up * v) * up; }

/// lambda over the loaded feet `idx` (count n) minimising the SplitOptions::cop_sigma /
/// ratio_sigma blend: KKT of the equality-constrained least squares, negatives clamped and the
/// rest renormalised (exact for two feet). `lambda` holds the ratios r on entry.
void blendShares(const std::vector<FootContact>& feet, const std::array<int, kMaxMomentFeet>& idx,
                 int n, const SimTK::Vec3& cop, const SimTK::Vec3& up, const SplitOptions& o,
                 Shares& lambda) {
  using Square =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMomentFeet, kMaxMomentFeet>;
  using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMomentFeet, 1>;
  const double wc = 1.0 / (o.cop_sigma * o.cop_sigma), wr = 1.0 / (o.ratio_sigma * o.ratio_sigma);
  std::array<SimTK::Vec3, kMaxMomentFeet> a;  // each loaded COP from the whole-body COP
  for (int i = 0; i < n; ++i) a[i] = horizontalOf(feet[idx[i]].cop - cop, up);
  Square H(n, n);
  Column b(n), ones = Column::Ones(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) H(i, j) = wc * (~a[i] * a[j]) + (i == j ? wr : 0.0);
    b(i) = wr * lambda[idx[i]];
  }
  const Eigen::LLT<Square> llt(H);
  const Column hb = llt.solve(b), h1 = llt.solve(ones);
  const double mu = (ones.dot(hb) - 1.0) / ones.dot(h1);
  const Column x = hb - mu * h1;
  double total = 0;
  for (int i = 0; i < n; ++i) total += std::max(0.0, x(i));
  if (!(total > 0) || !x.allFinite()) return;  // keep the ratios
  for (int i = 0; i < n; ++i) lambda[idx[i]] = std::max(0.0, x(i)) / total;
}

/// Each foot's share of the total (sum 1 over loaded feet), and the whole-body COP residual
/// `shift` (m, horizontal) every COP is moved by (zero unless SplitShares::Moment found it).
void computeShares(const GroundWrench& total, const SimTK::Vec3& up,
                   const std::vector<FootContact>& feet, const SplitOptions& o, double sum,
                   Shares& lambda, SimTK::Vec3& shift) {
  shift = SimTK::Vec3(0);
  std::array<int, kMaxMomentFeet> idx{};
  int n = 0;
  double height = 0;
  for (size_t i = 0; i < feet.size(); ++i) {
    const double r = std::max(0.0, feet[i].normal_force) / sum;
    if (i < lambda.size()) lambda[i] = r;
    if (r > 0 && n < kMaxMomentFeet) idx[n++] = static_cast<int>(i);
    height += r * (~up * feet[i].cop);
  }
  if (o.shares != SplitShares::Moment || feet.size() > lambda.size()) return;
  SimTK::Vec3 cop;
  if (!wholeBodyCop(total, up, height, o.min_normal_force, cop)) return;
  if (n > 1) blendShares(feet, idx, n, cop, up, o, lambda);
  if (!(o.cop_shift > 0)) return;
  SimTK::Vec3 mean(0);
  for (int i = 0; i < n; ++i) mean += lambda[idx[i]] * feet[idx[i]].cop;
  shift = horizontalOf(cop - mean, up);
  const double length = shift.norm();
  if (length > o.max_cop_shift) shift *= o.max_cop_shift / length;
  shift *= std::min(1.0, o.cop_shift);
}

}  // namespace

void splitGroundReaction(const GroundWrench& total, const SimTK::Vec3& mass_center,
                         const SimTK::Vec3& up, const std::vector<FootContact>& feet,
                         const SplitOptions& options, std::vector<ExternalWrench>& out) {
  if (out.size() != feet.size()) out.resize(feet.size());
  double sum = 0;
  for (const FootContact& f : feet) sum += std::max(0.0, f.normal_force);
  const bool loaded = sum >= options.min_normal_force && sum > 0;
  for (size_t i = 0; i < feet.size(); ++i) {
    out[i].body = feet[i].body;
    out[i].point = feet[i].cop;
    out[i].torque = out[i].force = SimTK::Vec3(0);
  }
  if (!loaded) return;
  Shares lambda{};
  SimTK::Vec3 shift;
  computeShares(total, up, feet, options, sum, lambda, shift);
  const auto share = [&](size_t i) {
    return i < lambda.size() ? lambda[i] : std::max(0.0, feet[i].normal_force) / sum;
  };
  // The floor pushes and cannot pull: a total pointing down (an acceleration estimate beyond
  // free fall) gives the feet no vertical share.
  const double vertical = std::max(0.0, ~up * total.force);
  const SimTK::Vec3 horizontal = horizontalOf(total.force, up);
  // Each foot's horizontal force as if its reaction pointed from its COP at the pivot above the
  // mass centre; what these leave of the total's horizontal part is shared like the vertical.
  const SimTK::Vec3 pivot = mass_center + options.pivot_height * up;
  SimTK::Vec3 guessed(0);
  for (size_t i = 0; i < feet.size(); ++i) {
    if (!(share(i) > 0)) continue;
    ExternalWrench& w = out[i];
    w.point += shift;
    const double v =
        options.measured_normal ? std::max(0.0, feet[i].normal_force) : share(i) * vertical;
    w.force = v * up;
    const SimTK::Vec3 d = pivot - w.point;
    const double height = ~up * d;
    if (height > options.min_pivot_height) w.force += v * horizontalOf(d, up) / height;
    guessed += horizontalOf(w.force, up);
  }
  SimTK::Vec3 moment_of_forces(0);
  for (size_t i = 0; i < feet.size(); ++i) {
    out[i].force += share(i) * (horizontal - guessed);
    moment_of_forces += out[i].point % out[i].force;
  }
  // The vertical part of what the COP forces leave of the total moment: the free moment.
  const SimTK::Vec3 free_vertical = (~up * (total.moment - moment_of_forces)) * up;
  for (size_t i = 0; i < feet.size(); ++i) out[i].torque = share(i) * free_vertical;
}

GroundWrench totalOf(const std::vector<ExternalWrench>& wrenches) {
  GroundWrench t;
  for (const ExternalWrench& w : wrenches) {
    t.force += w.force;
    t.moment += w.point % w.force + w.torque;
  }
  return t;
}

}  // namespace rtmsk::id
