// External wrenches from pressure insoles, for inverse dynamics. An insole measures one number
// per foot (the normal force) and where it acts (the centre of pressure, COP); the rest of the
// ground reaction is a modelling choice:
// - direction `Ground` (the published chain's choice): the measured force acts along ground's
//   vertical at the COP; `Foot`: along the insole's normal (tilts with the foot);
// - shear `Estimated` (beyond the paper): the total ground reaction follows from whole-body
//   dynamics (id/ground_reaction.h) and is split between the feet by the insoles' normal forces
//   at their COPs; `None`: the measured force alone, along `direction`.
// Frames: X_GI is the insole frame in ground (REP 103 insole axes: x forward, y left, z normal
// into the foot), p_IC the COP in the insole frame (m, z = 0).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rtmsk/id/ground_reaction.h"

namespace rtmsk::id {

enum class GrfDirection { Ground, Foot };
enum class GrfShear { None, Estimated };

/// Parses "ground"/"foot", "none"/"estimated" and "moment"/"normals" (SplitShares); throws
/// std::invalid_argument naming the value.
GrfDirection parseGrfDirection(const std::string& text);
GrfShear parseGrfShear(const std::string& text);
SplitShares parseGrfSplit(const std::string& text);

/// One insole's sample at the frame's instant.
struct InsoleReading {
  int body = -1;            ///< index into Model::bodies() the load acts on
  bool valid = false;       ///< false: no sample (missing, timed out): the foot carries nothing
  double normal_force = 0;  ///< N, along the insole normal
  SimTK::Transform X_GI;    ///< insole frame in ground
  SimTK::Vec3 p_IC{0};      ///< COP in the insole frame (m)
};

struct InsoleLoadOptions {
  GrfDirection direction = GrfDirection::Ground;
  GrfShear shear = GrfShear::Estimated;
  /// N: below this an insole carries nothing (swing; its COP is meaningless then).
  double min_force = 20.0;
  /// Estimated shear: see SplitOptions (measured_normal keeps each insole's normal force).
  SplitOptions split;
};

/// Per-instance (owns a WholeBodyDynamics for the shear estimate); the model is shared
/// read-only. assemble() never throws and allocates nothing after the first call with a given
/// number of insoles.
class InsoleLoads {
 public:
  InsoleLoads(std::shared_ptr<const model::Model> model, const InsoleLoadOptions& options);
  ~InsoleLoads();

  /// One wrench per loaded insole in `out` (q, qd, qdd in OpenSim order, used by the shear
  /// estimate only). Rejected when the shear estimate rejects the kinematics.
  Status assemble(const std::vector<double>& q, const std::vector<double>& qd,
                  const std::vector<double>& qdd, const std::vector<InsoleReading>& insoles,
                  std::vector<ExternalWrench>& out);

  const InsoleLoadOptions& options() const { return options_; }
  /// The whole-body total of the last assemble() with estimated shear (ground, about O).
  const GroundWrench& lastTotal() const { return total_; }

 private:
  std::shared_ptr<const model::Model> model_;
  InsoleLoadOptions options_;
  SimTK::Vec3 up_;  ///< ground's vertical: against gravity
  std::unique_ptr<WholeBodyDynamics> whole_;
  GroundWrench total_;
  std::vector<FootContact> feet_;
  std::vector<ExternalWrench> split_;
};

}  // namespace rtmsk::id
