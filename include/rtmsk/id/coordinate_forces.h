// The model's passive coordinate forces, which OpenSim's InverseDynamicsTool and
// StaticOptimization apply with gravity and the external loads (unless the ID setup's
// forces_to_exclude names them): CoordinateLimitForce and SpringGeneralizedForce.
#pragma once

#include <string>
#include <vector>

namespace rtmsk::model {
class Model;
}

namespace rtmsk::id {

class CoordinateForces {
 public:
  struct Force {
    std::string name;
    std::string type;     ///< OpenSim class
    int coordinate = -1;  ///< index into Model::coordinates()
    // CoordinateLimitForce, in rad (or m) units as OpenSim converts them for rotational
    // coordinates: limits, stiffnesses per rad, damping per rad/s, transition width.
    double q_up = 0, q_low = 0, k_up = 0, k_low = 0, damping = 0, width = 0;
    // SpringGeneralizedForce: -stiffness (q - rest_length) - viscosity qdot.
    double stiffness = 0, rest_length = 0, viscosity = 0;
  };

  CoordinateForces() = default;
  /// Reads the ForceSet of `model` (enabled forces only). Throws io::XmlError naming the element
  /// for an unknown coordinate.
  explicit CoordinateForces(const model::Model& model);

  /// Drops the forces whose name is listed (ID's forces_to_exclude); returns how many.
  int exclude(const std::vector<std::string>& names);
  const std::vector<Force>& forces() const { return forces_; }
  bool empty() const { return forces_.empty(); }

  /// Generalized force of one force at (q, qd) of its coordinate.
  static double generalizedForce(const Force& f, double q, double qd);
  /// Potential energy stored in the force's spring (OpenSim's computePotentialEnergy; a
  /// CoordinateLimitForce's force file column "PotentialEnergy").
  static double potentialEnergy(const Force& f, double q);
  /// The force named `name`, or null.
  const Force* find(const std::string& name) const;
  /// Adds every force's generalized force into out[coordinate]; q, qd in coordinate order.
  void add(const double* q, const double* qd, double* out) const;

 private:
  std::vector<Force> forces_;
};

}  // namespace rtmsk::id
