#include "rtmsk/id/insole_loads.h"

#include <stdexcept>

namespace rtmsk::id {

GrfDirection parseGrfDirection(const std::string& text) {
  if (text == "ground") return GrfDirection::Ground;
  if (text == "foot") return GrfDirection::Foot;
  throw std::invalid_argument("grf_direction '" + text + "': expected ground or foot");
}

GrfShear parseGrfShear(const std::string& text) {
  if (text == "estimated") return GrfShear::Estimated;
  if (text == "none") return GrfShear::None;
  throw std::invalid_argument("grf_shear '" + text + "': expected estimated or none");
}

SplitShares parseGrfSplit(const std::string& text) {
  if (text == "moment") return SplitShares::Moment;
  if (text == "normals") return SplitShares::Normals;
  throw std::invalid_argument("grf_split '" + text + "': expected moment or normals");
}

InsoleLoads::InsoleLoads(std::shared_ptr<const model::Model> model,
                         const InsoleLoadOptions& options)
    : model_(std::move(model)), options_(options) {
  const SimTK::Vec3 g = model_->gravity();
  up_ = g.norm() > 0 ? SimTK::Vec3(g / (-g.norm())) : SimTK::Vec3(0, 1, 0);
  if (options_.shear == GrfShear::Estimated) whole_ = std::make_unique<WholeBodyDynamics>(model_);
}

InsoleLoads::~InsoleLoads() = default;

Status InsoleLoads::assemble(const std::vector<double>& q, const std::vector<double>& qd,
                             const std::vector<double>& qdd,
                             const std::vector<InsoleReading>& insoles,
                             std::vector<ExternalWrench>& out) {
  out.clear();
  feet_.clear();
  for (const InsoleReading& in : insoles) {
    if (!in.valid || !(in.normal_force >= options_.min_force)) continue;
    const SimTK::Vec3 normal = in.X_GI.R() * SimTK::Vec3(0, 0, 1);
    const SimTK::Vec3 cop = in.X_GI * in.p_IC;
    ExternalWrench w;
    w.body = in.body;
    w.point = cop;
    w.force = in.normal_force * (options_.direction == GrfDirection::Foot ? normal : up_);
    out.push_back(w);
    feet_.push_back({in.body, std::max(0.0, ~up_ * w.force), cop});
  }
  if (options_.shear == GrfShear::None || feet_.empty()) return Status::Ok;
  if (whole_->compute(q, qd, qdd, total_) != Status::Ok) return Status::Rejected;
  splitGroundReaction(total_, whole_->massCenter(), up_, feet_, options_.split, split_);
  out.assign(split_.begin(), split_.end());
  return Status::Ok;
}

}  // namespace rtmsk::id
