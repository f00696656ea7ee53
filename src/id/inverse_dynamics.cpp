// Inverse dynamics as OpenSim's InverseDynamicsSolver: gravity and external wrenches as applied
// body forces, SimbodyMatterSubsystem::calcResidualForceIgnoringConstraints for tau.
#include "rtmsk/id/inverse_dynamics.h"

#include <cmath>

#include "rtmsk/model/function.h"
#include "rtmsk/model/model.h"
#include "tree_dynamics.h"

namespace rtmsk::id {

namespace {
// Passive model forces help the motion: the residual the actuators must supply drops by them.
void subtractCoordinateForces(const CoordinateForces& forces, const std::vector<double>& q,
                              const std::vector<double>& qd, std::vector<double>& tau) {
  for (const auto& f : forces.forces())
    tau[f.coordinate] -= CoordinateForces::generalizedForce(f, q[f.coordinate], qd[f.coordinate]);
}
}  // namespace

struct InverseDynamics::Impl {
  std::shared_ptr<const model::Model> model;
  SimTK::State state;
  SimTK::Vector mobility_forces;
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  SimTK::Vector udot;
  SimTK::Vector residual;
  std::vector<double> mass;      // per bodies() index
  std::vector<SimTK::Vec3> com;  // per bodies() index
  std::unique_ptr<detail::TreeDynamics> tree;
  std::string simbody_reason;
  CoordinateForces coordinate_forces;
};

InverseDynamics::InverseDynamics(std::shared_ptr<const model::Model> model, Engine engine)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.model = std::move(model);
  m.coordinate_forces = CoordinateForces(*m.model);
  if (engine == Engine::Auto)
    m.tree = detail::TreeDynamics::create(*m.model, &m.simbody_reason);
  else
    m.simbody_reason = "Simbody requested";
  m.state = m.model->defaultState();
  const int nu = m.state.getNU();
  const int nb = m.model->matter().getNumBodies();
  m.mobility_forces.resize(nu);
  m.mobility_forces = 0;
  m.body_forces.resize(nb);
  m.udot.resize(nu);
  m.residual.resize(nu);
  for (const auto& b : m.model->bodies()) {
    m.mass.push_back(b.mass);
    m.com.push_back(b.mass_center);
  }
}

InverseDynamics::~InverseDynamics() = default;

const model::Model& InverseDynamics::model() const { return *impl_->model; }
const CoordinateForces& InverseDynamics::coordinateForces() const {
  return impl_->coordinate_forces;
}
int InverseDynamics::excludeForces(const std::vector<std::string>& names) {
  return impl_->coordinate_forces.exclude(names);
}
bool InverseDynamics::jointLoad(int body, SimTK::Vec3& torque, SimTK::Vec3& force) const {
  const Impl& m = *impl_;
  if (!m.tree || body <= 0 || body >= static_cast<int>(m.model->bodies().size())) return false;
  torque = m.tree->jointTorque(body);
  force = m.tree->jointForce(body);
  return true;
}

Status InverseDynamics::accelerations(const std::vector<double>& q, const std::vector<double>& qd,
                                      const std::vector<ExternalWrench>& wrenches,
                                      const std::vector<double>& generalized,
                                      std::vector<double>& qdd) {
  Impl& m = *impl_;
  const auto& coords = m.model->coordinates();
  const size_t n = coords.size();
  if (!m.tree || generalized.size() != n || q.size() != n || qd.size() != n)
    return Status::Rejected;
  // Couplers q_d = scale f(q_i): qdot_d = s qdot_i, qddot_d = s qddot_i + c with s = scale f',
  // c = scale f'' qdot_i^2 (u = N v plus the curvature term). One independent coordinate that
  // is itself free, as in the models OpenSim ships.
  struct Coupling {
    int dep, indep;
    double s, c;
  };
  std::vector<Coupling> couplings;
  std::vector<char> is_dependent(n, 0);
  for (const model::CouplerInfo& k : m.model->couplers()) {
    if (!k.enforced) continue;
    const auto* f = dynamic_cast<const model::ScalarFunction*>(k.function.get());
    if (k.independent.size() != 1 || !f) return Status::Rejected;
    const int i = k.independent[0];
    const double x = q[i];
    couplings.push_back({k.dependent, i, k.scale * f->derivative(x, 1),
                         k.scale * f->derivative(x, 2) * qd[i] * qd[i]});
    is_dependent[k.dependent] = 1;
  }
  for (const Coupling& c : couplings)
    if (is_dependent[c.indep] || coords[c.indep].locked || coords[c.indep].prescribed)
      return Status::Rejected;
  std::vector<int> free;
  for (size_t i = 0; i < n; ++i)
    if (!coords[i].locked && !coords[i].prescribed && !is_dependent[i])
      free.push_back(static_cast<int>(i));
  const size_t k = free.size();
  // N^T applied to a generalized-force vector, on the free coordinates.
  auto project = [&](const std::vector<double>& f, size_t b) {
    double v = f[free[b]];
    for (const Coupling& c : couplings)
      if (c.indep == free[b]) v += c.s * f[c.dep];
    return v;
  };
  std::vector<double> bias(n), col(n), rhs(k), M(k * k);
  qdd.assign(n, 0.0);
  for (const Coupling& c : couplings) qdd[c.dep] = c.c;
  if (solve(q, qd, qdd, wrenches, bias) != Status::Ok) return Status::Rejected;
  for (size_t b = 0; b < k; ++b) rhs[b] = project(generalized, b) - project(bias, b);
  // N^T M N, one unit free acceleration (and the dependents it drives) at a time.
  for (size_t a = 0; a < k; ++a) {
    qdd.assign(n, 0.0);
    qdd[free[a]] = 1.0;
    for (const Coupling& c : couplings)
      if (c.indep == free[a]) qdd[c.dep] = c.s;
    if (solve(q, qd, qdd, wrenches, col) != Status::Ok) return Status::Rejected;
    for (size_t i = 0; i < n; ++i) col[i] -= bias[i];
    for (size_t b = 0; b < k; ++b) M[b * k + a] = project(col, b);
  }
  // Cholesky (N^T M N is symmetric positive definite for a valid tree).
  for (size_t i = 0; i < k; ++i) {
    for (size_t j = 0; j <= i; ++j) {
      double sum = M[i * k + j];
      for (size_t p = 0; p < j; ++p) sum -= M[i * k + p] * M[j * k + p];
      if (i == j) {
        if (!(sum > 0)) return Status::Rejected;
        M[i * k + i] = std::sqrt(sum);
      } else {
        M[i * k + j] = sum / M[j * k + j];
      }
    }
  }
  for (size_t i = 0; i < k; ++i) {  // L y = rhs
    double sum = rhs[i];
    for (size_t p = 0; p < i; ++p) sum -= M[i * k + p] * rhs[p];
    rhs[i] = sum / M[i * k + i];
  }
  for (size_t i = k; i-- > 0;) {  // L^T x = y
    double sum = rhs[i];
    for (size_t p = i + 1; p < k; ++p) sum -= M[p * k + i] * rhs[p];
    rhs[i] = sum / M[i * k + i];
  }
  qdd.assign(n, 0.0);
  for (size_t a = 0; a < k; ++a) qdd[free[a]] = rhs[a];
  for (const Coupling& c : couplings) qdd[c.dep] = c.s * qdd[c.indep] + c.c;
  return solve(q, qd, qdd, wrenches, col);
}

bool InverseDynamics::usesRecursivePass() const { return impl_->tree != nullptr; }
const std::string& InverseDynamics::simbodyReason() const { return impl_->simbody_reason; }

Status InverseDynamics::solve(const std::vector<double>& q, const std::vector<double>& qd,
                              const std::vector<double>& qdd,
                              const std::vector<ExternalWrench>& wrenches,
                              std::vector<double>& tau) {
  Impl& m = *impl_;
  const auto& coords = m.model->coordinates();
  const size_t n = coords.size();
  if (q.size() != n || qd.size() != n || qdd.size() != n || tau.size() != n)
    return Status::Rejected;
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(q[i]) || !std::isfinite(qd[i]) || !std::isfinite(qdd[i]))
      return Status::Rejected;
  const int nbodies = static_cast<int>(m.model->bodies().size());
  for (const auto& w : wrenches) {
    if (w.body < 0 || w.body >= nbodies) return Status::Rejected;
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(w.force[k]) || !std::isfinite(w.point[k]) || !std::isfinite(w.torque[k]))
        return Status::Rejected;
  }
  if (m.tree) {
    m.tree->solve(q.data(), qd.data(), qdd.data(), wrenches, tau.data());
    subtractCoordinateForces(m.coordinate_forces, q, qd, tau);
    return Status::Ok;
  }
  // The file's values go in as they are, dependent (coupled) coordinates included, as
  // InverseDynamicsTool sets every q from its spline.
  SimTK::Vector& sq = m.state.updQ();
  SimTK::Vector& su = m.state.updU();
  for (size_t i = 0; i < n; ++i) {
    sq[coords[i].q_index] = q[i];
    su[coords[i].u_index] = qd[i];
    m.udot[coords[i].u_index] = qdd[i];
  }
  const SimTK::SimbodyMatterSubsystem& matter = m.model->matter();
  m.model->system().realize(m.state, SimTK::Stage::Velocity);

  // Applied body forces in ground, about each body origin (Simbody's convention): gravity at the
  // mass centre (Force::Gravity) plus the external wrenches.
  const SimTK::Vec3 g = m.model->gravity();
  const auto& bodies = m.model->bodies();
  m.body_forces = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  for (int b = 1; b < nbodies; ++b) {
    if (m.mass[b] == 0) continue;
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(bodies[b].mobod);
    const SimTK::Vec3 r = mb.getBodyRotation(m.state) * m.com[b];
    const SimTK::Vec3 f = m.mass[b] * g;
    m.body_forces[bodies[b].mobod] += SimTK::SpatialVec(r % f, f);
  }
  for (const auto& w : wrenches) {
    if (w.body == 0) continue;  // on ground: no effect on the coordinates
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(bodies[w.body].mobod);
    const SimTK::Vec3 r = w.point - mb.getBodyOriginLocation(m.state);
    m.body_forces[bodies[w.body].mobod] += SimTK::SpatialVec(r % w.force + w.torque, w.force);
  }
  matter.calcResidualForceIgnoringConstraints(m.state, m.mobility_forces, m.body_forces, m.udot,
                                              m.residual);
  for (size_t i = 0; i < n; ++i) tau[i] = m.residual[coords[i].u_index];
  subtractCoordinateForces(m.coordinate_forces, q, qd, tau);
  return Status::Ok;
}

}  // namespace rtmsk::id
