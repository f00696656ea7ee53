// Frames of OpenSim's 92-muscle walking tutorial (Estimating_Joint_Reaction_Loads) for the SO
// tests and benchmarks: q from the kinematics file, qd and qdd by central differences, and the
// generalized forces from rtmsk's inverse dynamics without ground loads (swing-like frames).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rtmsk/id/inverse_dynamics.h"
#include "rtmsk/io/data_path.h"
#include "rtmsk/io/table.h"
#include "rtmsk/model/model.h"

namespace rtmsk::so::walk_test {

inline const char* kWalkDir = "opensim-models/Tutorials/Estimating_Joint_Reaction_Loads/";

struct WalkFrames {
  std::shared_ptr<const model::Model> model;
  std::vector<std::vector<double>> q, qd, tau;
};

/// Up to `count` frames, from file row `first_row` every `stride` rows.
inline WalkFrames loadWalkFrames(size_t first_row, size_t stride, size_t count) {
  WalkFrames w;
  w.model = model::Model::load(
      io::dataFile(std::string(kWalkDir) + "subject01_simbody_adjusted_StaticOp.osim"));
  const io::Table k =
      io::readStorage(io::dataFile(std::string(kWalkDir) + "subject01_walk1_Kinematics.sto"));
  const auto& coords = w.model->coordinates();
  id::InverseDynamics id(w.model);
  for (size_t row = first_row; row + 2 < k.rows() && w.q.size() < count; row += stride) {
    std::vector<double> q[3];
    for (int d = 0; d < 3; ++d) {
      q[d].assign(coords.size(), 0.0);
      for (size_t c = 0; c < coords.size(); ++c) {
        const int col = k.find(coords[c].name);
        if (col >= 0) q[d][c] = k.at(row + d, col);
      }
      w.model->degreesToRadians(q[d]);
    }
    const double h = k.time[row + 1] - k.time[row];
    std::vector<double> qd(coords.size()), qdd(coords.size()), tau(coords.size());
    for (size_t c = 0; c < coords.size(); ++c) {
      qd[c] = (q[2][c] - q[0][c]) / (2 * h);
      qdd[c] = (q[2][c] - 2 * q[1][c] + q[0][c]) / (h * h);
    }
    if (id.solve(q[1], qd, qdd, {}, tau) != id::Status::Ok)
      throw std::runtime_error("walking frame rejected by inverse dynamics");
    w.q.push_back(q[1]);
    w.qd.push_back(qd);
    w.tau.push_back(tau);
  }
  return w;
}

}  // namespace rtmsk::so::walk_test
