// CoordinateLimitForce as OpenSim 4 defines it (a quintic-step stiffness beyond each limit, the
// same transition scaling the damping) and SpringGeneralizedForce.
#include "rtmsk/id/coordinate_forces.h"

#include <algorithm>

#include "rtmsk/io/xml.h"
#include "rtmsk/model/model.h"

namespace rtmsk::id {

namespace {

// SimTK::Function::Step: y0 below x0, y1 above x1, and the quintic 10t^3 - 15t^4 + 6t^5 between.
double step(double y0, double y1, double x0, double x1, double x) {
  if (x <= x0) return y0;
  if (x >= x1) return y1;
  const double t = (x - x0) / (x1 - x0);
  return y0 + (y1 - y0) * t * t * t * (10 - 15 * t + 6 * t * t);
}

}  // namespace

CoordinateForces::CoordinateForces(const model::Model& model) {
  const io::XmlElement& mo = model.document().object();
  const io::XmlElement* set = mo.child("ForceSet");
  const io::XmlElement* objects = set ? set->child("objects") : nullptr;
  if (!objects) return;
  for (const io::XmlElement& e : objects->children) {
    const bool limit = e.tag == "CoordinateLimitForce";
    if ((!limit && e.tag != "SpringGeneralizedForce") || !e.appliesForce()) continue;
    Force f;
    f.name = e.name();
    f.type = e.tag;
    const std::string coord = e.getStringOr("coordinate", "");
    f.coordinate = model.findCoordinate(coord);
    if (f.coordinate < 0) e.fail(e.tag + " names no coordinate of the model ('" + coord + "')");
    if (limit) {
      // OpenSim gives rotational limits in degrees and stiffness per degree.
      const double w =
          model.coordinates()[f.coordinate].motion_type == model::MotionType::Rotational
              ? SimTK_DEGREE_TO_RADIAN
              : 1.0;
      f.q_up = w * e.getDoubleOr("upper_limit", 0);
      f.q_low = w * e.getDoubleOr("lower_limit", 0);
      f.k_up = e.getDoubleOr("upper_stiffness", 0) / w;
      f.k_low = e.getDoubleOr("lower_stiffness", 0) / w;
      f.damping = e.getDoubleOr("damping", 0) / w;
      f.width = w * e.getDoubleOr("transition", 0);
    } else {
      f.stiffness = e.getDoubleOr("stiffness", 0);
      f.rest_length = e.getDoubleOr("rest_length", 0);
      f.viscosity = e.getDoubleOr("viscosity", 0);
    }
    forces_.push_back(f);
  }
}

int CoordinateForces::exclude(const std::vector<std::string>& names) {
  const size_t before = forces_.size();
  forces_.erase(std::remove_if(forces_.begin(), forces_.end(),
                               [&](const Force& f) {
                                 return std::find(names.begin(), names.end(), f.name) !=
                                        names.end();
                               }),
                forces_.end());
  return static_cast<int>(before - forces_.size());
}

double CoordinateForces::generalizedForce(const Force& f, double q, double qd) {
  if (f.type == "SpringGeneralizedForce")
    return -f.stiffness * (q - f.rest_length) - f.viscosity * qd;
  // The transition fractions (OpenSim divides the stepped stiffness by the stiffness, which is
  // the same fraction when the stiffness is not zero).
  const double up = step(0, 1, f.q_up, f.q_up + f.width, q);
  const double low = step(1, 0, f.q_low - f.width, f.q_low, q);
  return -f.k_up * up * (q - f.q_up) + f.k_low * low * (f.q_low - q) - f.damping * (up + low) * qd;
}

double CoordinateForces::potentialEnergy(const Force& f, double q) {
  if (f.type == "SpringGeneralizedForce")
    return 0.5 * f.stiffness * (q - f.rest_length) * (q - f.rest_length);
  double k = 0, delta = 0;
  if (q > f.q_up) {
    k = f.k_up;
    delta = q - f.q_up;
  } else if (q < f.q_low) {
    k = f.k_low;
    delta = f.q_low - q;
  } else {
    return 0;
  }
  const double w = f.width;
  // The integral of k * step(x) * x over the penetration; past the transition, the quintic's
  // integral (5/14 - 1/2) k w^2 plus the linear spring's.
  if (delta >= w) return k * ((-2.0 / 14.0) * w * w + 0.5 * delta * delta);
  const double x = delta / w;
  return k * x * x * x * (2.0 - 2.5 * x + (6.0 / 7.0) * x * x) * delta * delta;
}

const CoordinateForces::Force* CoordinateForces::find(const std::string& name) const {
  for (const Force& f : forces_)
    if (f.name == name) return &f;
  return nullptr;
}

void CoordinateForces::add(const double* q, const double* qd, double* out) const {
  for (const Force& f : forces_)
    out[f.coordinate] += generalizedForce(f, q[f.coordinate], qd[f.coordinate]);
}

}  // namespace rtmsk::id
