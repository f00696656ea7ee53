#include "load_signals.h"

#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "rtmsk/filter/offline.h"
#include "rtmsk/io/external_loads.h"
#include "rtmsk/io/table.h"

namespace rtmsk::tools::detail {
namespace {

[[noreturn]] void error(const std::string& message) { throw std::runtime_error(message); }

// One scalar series with OpenSim's function choice by sample count (ExternalForce).
class Series {
 public:
  Series() = default;
  Series(const std::vector<double>& t, const std::vector<double>& y) : t_(t), y_(y) {
    if (t.size() >= 4) spline_ = std::make_shared<filter::GcvSpline>(3, t, y);
  }
  double value(double t) const {
    if (spline_) return spline_->value(t);
    if (y_.size() == 1) return y_[0];
    size_t k = 0;
    while (k + 2 < t_.size() && t > t_[k + 1]) ++k;
    return y_[k] + (t - t_[k]) * (y_[k + 1] - y_[k]) / (t_[k + 1] - t_[k]);
  }

 private:
  std::vector<double> t_, y_;
  std::shared_ptr<filter::GcvSpline> spline_;
};

struct Load {
  std::string name, body_name;
  int applied_to = -1, force_in = 0, point_in = 0;
  bool has_force = false, has_point = false, has_torque = false;
  Series f[3], p[3], m[3];
};

std::vector<size_t> columnsFor(const io::Table& t, const std::string& prefix,
                               const std::string& force, const char* what) {
  std::vector<size_t> cols;
  for (size_t c = 0; c < t.columns(); ++c)
    if (t.labels[c].compare(0, prefix.size(), prefix) == 0) cols.push_back(c);
  if (cols.size() != 3)
    error("ExternalForce '" + force + "': " + std::to_string(cols.size()) +
          " columns of the load data start with the " + what + " identifier '" + prefix +
          "' (3 needed)");
  return cols;
}

int bodyOrGround(const model::Model& m, const std::string& name, const std::string& force,
                 std::ostream& log) {
  const int b = m.findBody(name);
  if (b >= 0) return b;
  log << "warning: ExternalForce '" << force << "': no body '" << name
      << "' to express it in; ground is assumed (as OpenSim)\n";
  return 0;
}

}  // namespace

struct LoadSignals::Impl {
  const model::Model* model = nullptr;
  std::vector<Load> loads;
};

LoadSignals::LoadSignals(const std::string& xml, const model::Model& model, std::ostream& log)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = &model;
  const io::ExternalLoadsSpec spec = io::readExternalLoads(xml);
  if (spec.datafile.empty() && spec.forces.empty() && !spec.other_forces.empty())
    error(xml + ": ExternalLoads holds only " + spec.other_forces.front() +
          " (the OpenSim 2.x form with inline functions), which rtmsk does not read; give "
          "ExternalForce objects and a <datafile> (e.g. the trial's _grf.xml)");
  if (spec.datafile.empty()) error(xml + ": ExternalLoads names no datafile");
  if (!std::filesystem::exists(spec.datafile))
    error(xml + ": ExternalLoads datafile '" + spec.datafile + "' does not exist");
  for (const auto& o : spec.other_forces)
    log << "warning: " << xml << ": " << o << " in ExternalLoads is not applied\n";
  const io::Table data = io::readStorage(spec.datafile);
  if (data.rows() < 1) error(spec.datafile + ": no rows");
  for (const auto& f : spec.forces) {
    if (!f.applies_force) continue;
    Load s;
    s.name = f.name;
    s.body_name = f.applied_to_body;
    s.applied_to = model.findBody(f.applied_to_body);
    if (s.applied_to < 0)
      error(xml + ": ExternalForce '" + f.name + "': could not find body '" + f.applied_to_body +
            "' to apply force to");
    s.force_in = bodyOrGround(model, f.force_expressed_in_body, f.name, log);
    s.has_force = !f.force_identifier.empty();
    s.has_point = !f.point_identifier.empty();
    s.has_torque = !f.torque_identifier.empty();
    if (!s.has_force && !s.has_torque)
      error(xml + ": ExternalForce '" + f.name + "' applies neither a force nor a torque");
    if (s.has_point) s.point_in = bodyOrGround(model, f.point_expressed_in_body, f.name, log);
    auto fill = [&](Series* sig, const std::string& id, const char* what) {
      const auto cols = columnsFor(data, id, f.name, what);
      for (int k = 0; k < 3; ++k) sig[k] = Series(data.time, data.column(cols[k]));
    };
    if (s.has_force) fill(s.f, f.force_identifier, "force");
    if (s.has_force && s.has_point) fill(s.p, f.point_identifier, "point");
    if (s.has_torque) fill(s.m, f.torque_identifier, "torque");
    impl_->loads.push_back(std::move(s));
  }
}

std::unique_ptr<LoadSignals> readSetupLoads(const io::XmlDocument& setup, const model::Model& model,
                                            std::ostream& log) {
  const io::XmlElement& tool = setup.object();
  const std::string file = tool.getStringOr("external_loads_file", "");
  if (file.empty() || file == "Unassigned") return nullptr;
  const std::string path = setup.resolve(file);
  if (!std::filesystem::exists(path))
    tool.fail("external_loads_file '" + path + "' does not exist");
  return std::make_unique<LoadSignals>(path, model, log);
}

LoadSignals::~LoadSignals() = default;
LoadSignals::LoadSignals(LoadSignals&&) noexcept = default;
size_t LoadSignals::size() const { return impl_->loads.size(); }

std::vector<std::string> LoadSignals::labels(size_t k) const {
  const Load& l = impl_->loads[k];
  std::vector<std::string> out;
  for (const char* s : {"Fx", "Fy", "Fz", "px", "py", "pz", "Tx", "Ty", "Tz"})
    out.push_back(l.body_name + "_" + l.name + "_" + s);
  return out;
}

void LoadSignals::evaluate(const SimTK::State& state, double t,
                           std::vector<id::ExternalWrench>& out) const {
  const model::Model& model = *impl_->model;
  out.resize(impl_->loads.size());
  for (size_t i = 0; i < impl_->loads.size(); ++i) {
    const Load& s = impl_->loads[i];
    id::ExternalWrench& w = out[i];
    w.body = s.applied_to;
    const SimTK::Rotation R_GF = model.bodyPose(state, s.force_in).R();
    w.force = w.torque = SimTK::Vec3(0);
    w.point = model.bodyPose(state, s.applied_to).p();
    if (s.has_force) {
      w.force = R_GF * SimTK::Vec3(s.f[0].value(t), s.f[1].value(t), s.f[2].value(t));
      if (s.has_point)
        w.point = model.bodyPose(state, s.point_in) *
                  SimTK::Vec3(s.p[0].value(t), s.p[1].value(t), s.p[2].value(t));
    }
    if (s.has_torque)
      w.torque = R_GF * SimTK::Vec3(s.m[0].value(t), s.m[1].value(t), s.m[2].value(t));
  }
}

}  // namespace rtmsk::tools::detail
