// Ground reaction from whole-body dynamics: what pressure insoles cannot measure (shear, and the
// total load when they under-read) follows from the motion itself. Newton-Euler on the whole
// system, with ground axes and the ground origin O as reference point:
//   F   = sum_b m_b (a_b - g)                                   (N, ground axes)
//   M_O = sum_b [ c_b x m_b (a_b - g) + I_b alpha_b + w_b x (I_b w_b) ]   (N m, about O)
// where c_b, a_b are body b's mass-centre position and acceleration, w_b, alpha_b its angular
// velocity and acceleration and I_b its central inertia in ground axes. (F, M_O) is the total
// external wrench that the model's motion requires (the rate of change of linear momentum and
// of angular momentum about O, less gravity); with every external load being the ground's, it
// is the total ground reaction. splitGroundReaction() shares it between the feet.
#pragma once

#include <memory>
#include <vector>

#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/model/model.h"

namespace rtmsk::id {

/// A wrench in ground axes about the ground origin: force (N) and moment (N m).
struct GroundWrench {
  SimTK::Vec3 force{0};
  SimTK::Vec3 moment{0};
};

/// Total external wrench from q, qd, qdd. Per-instance (owns its SimTK::State and scratch); the
/// model is shared read-only. compute() never throws and allocates nothing of its own after
/// construction (Simbody's realize(Velocity) does the kinematics).
class WholeBodyDynamics {
 public:
  explicit WholeBodyDynamics(std::shared_ptr<const model::Model> model);
  ~WholeBodyDynamics();

  /// q, qd, qdd in OpenSim coordinate order (rad, m, and their rates), taken as given (no
  /// coupler update). Rejected on wrong sizes or non-finite input.
  Status compute(const std::vector<double>& q, const std::vector<double>& qd,
                 const std::vector<double>& qdd, GroundWrench& total);

  double totalMass() const;  ///< kg, sum of the bodies' masses
  /// Whole-body mass centre (m, ground) at the q of the last successful compute().
  const SimTK::Vec3& massCenter() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One foot's contact as the insoles see it.
struct FootContact {
  int body = -1;            ///< index into Model::bodies() the reaction is applied to
  double normal_force = 0;  ///< N along `up` measured by the insole (negative read as 0)
  SimTK::Vec3 cop{0};       ///< centre of pressure in ground (m)
};

/// How the vertical part of the total is shared between the feet.
enum class SplitShares {
  /// In proportion to the insoles' normal forces (the published chain's rule).
  Normals,
  /// Where the whole body's centre of pressure lies between the insoles' COPs: the total
  /// moment's horizontal part fixes the point on the floor where the total acts (what one force
  /// plate under both feet would report); the shares are those whose COP-weighted mean comes
  /// closest to it, pulled towards the normal forces' ratio (a least-squares blend, below).
  /// Insoles that misread the load (OpenGo: up to 44 % low, hysteresis at heel strike and
  /// push-off) then only tell which feet are loaded and where their COPs are.
  Moment,
};

struct SplitOptions {
  /// N: the feet together below this carry nothing (flight, or insoles off).
  double min_normal_force = 20.0;
  /// Normal (vertical) component of each foot from its insole instead of its share of the
  /// dynamics total (insoles that read the load well; the default trusts the dynamics).
  bool measured_normal = false;
  /// m: a COP closer than this below the pivot gets no direction guess (see below).
  double min_pivot_height = 0.1;
  /// m above the mass centre along `up`: the point the feet's reactions are first taken to point
  /// at. Walking humans' ground reactions pass a virtual pivot point above the mass centre
  /// (Maus et al. 2010, Nat. Commun. 1:1); 0.2 m is the best of a sweep 0-0.5 m on the Gait2354
  /// trial (test_id_ground_reaction, InsoleSplit.*), 0 the plain inverted pendulum.
  double pivot_height = 0.2;
  SplitShares shares = SplitShares::Moment;
  /// Moment shares: the uncertainties that weigh the two sources of the share lambda_i
  /// against each other: the whole-body COP c (m; the dynamics' moment error over the body
  /// weight) and the normal forces' ratio r_i (dimensionless). Minimised over lambda
  /// (sum lambda_i = 1, lambda_i >= 0):
  ///   |sum_i lambda_i p_i - c|^2 / cop_sigma^2 + sum_i (lambda_i - r_i)^2 / ratio_sigma^2
  /// (horizontal parts). Feet 0.5 m apart weigh c about 12:1 over the ratio with the
  /// defaults; feet side by side (standing) leave the ratio. The defaults and cop_shift's are
  /// the best of a sweep on the Gait2354 trial with the simulator's ideal and realistic insoles
  /// (test_id_ground_reaction, InsoleSplit.*; README "Ground reactions from insoles").
  double cop_sigma = 0.03;
  double ratio_sigma = 0.3;
  /// 0..1: how much of what the shared COPs leave of the whole-body COP moves every COP
  /// (1: the feet's forces reproduce the total's horizontal moment; in single support the COP
  /// is then the whole-body COP, as a force plate would place it; 0: the insoles' COPs). The
  /// insole COP and the dynamics' COP both err (the insole: its 16 sensors' layout; the
  /// dynamics: the kinematics' moment error over the body weight): the default takes the mean.
  /// At most max_cop_shift.
  double cop_shift = 0.5;
  double max_cop_shift = 0.1;  ///< m
};

/// Shares `total` between the feet, each foot's reaction applied at its COP:
/// - vertical (along the unit vector `up`, ground axes): the total's vertical part (0 when it
///   points down: the floor cannot pull) by the shares (SplitShares; single support: all of it
///   on the stance foot), or each foot's measured normal force (SplitOptions::measured_normal);
/// - COP: the insole's, moved by cop_shift of the whole-body COP residual (SplitOptions);
/// - horizontal: each foot's reaction is first taken to point from its COP at the pivot c,
///   pivot_height above the whole-body mass centre `mass_center` (the inverted-pendulum
///   picture: in double support the trailing foot pushes forward while the leading foot
///   brakes), V_i (c - p_i)_h / ((c - p_i) . up) with V_i its vertical force; what these leave of
///   the total's horizontal part is shared by the shares, so the feet together carry exactly the
///   total;
/// - free torque: what the COP forces leave of the total moment about `up`, by the shares
///   (its horizontal remainder is not applied: a free torque with a horizontal component would
///   move the COP off the insole).
/// When the feet carry less than min_normal_force together, every share is zero. `out` gets one
/// wrench per foot (resized only when its size differs: no allocation per frame otherwise).
void splitGroundReaction(const GroundWrench& total, const SimTK::Vec3& mass_center,
                         const SimTK::Vec3& up, const std::vector<FootContact>& feet,
                         const SplitOptions& options, std::vector<ExternalWrench>& out);

/// The point on the plane {x : up . x = height} where `total` acts with a moment along `up`
/// only (a force plate's COP formula, for any vertical `up`); false when the total's vertical
/// force is below min_vertical (N) or the inputs are not finite.
bool wholeBodyCop(const GroundWrench& total, const SimTK::Vec3& up, double height,
                  double min_vertical, SimTK::Vec3& cop);

/// The total of wrenches applied at points (ground axes), about the ground origin.
GroundWrench totalOf(const std::vector<ExternalWrench>& wrenches);

}  // namespace rtmsk::id
