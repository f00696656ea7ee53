// Comparing rtmsk/Kinematics streams in the ROS tests of the setups on a bag
// (test_ar_record_replay, test_lower_body_replay, test_forceplate_replay,
// test_other_model_replay): against a reference table (a simulator's
// rendered truth, OpenSim's IK .mot) and one stream against another (the live chain against its
// replay). Not real-time. Angles: Kinematics.q in rad, the tables in degrees (inDegrees=yes).
#pragma once

#include <gtest/gtest.h>
#include <rtmsk/Kinematics.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rtmsk/io/table.h"

namespace rtmsk::test {

/// Position of `name` in `names`, -1 if absent.
inline int indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// Column `column` of `ref` at time t: linear between the rows around t (the first or last two
/// rows outside ref's span). `ref` has at least two rows.
inline double valueAt(const rtmsk::io::Table& ref, std::size_t column, double t) {
  const auto hi = std::lower_bound(ref.time.begin() + 1, ref.time.end() - 1, t);
  const std::size_t i = static_cast<std::size_t>(hi - ref.time.begin());
  const double a = (t - ref.time[i - 1]) / (ref.time[i] - ref.time[i - 1]);
  return (1 - a) * ref.at(i - 1, column) + a * ref.at(i, column);
}

/// Error of one rotational coordinate against a reference column (deg).
struct ColumnError {
  double rms = 0, max = 0;  ///< deg
  std::size_t frames = 0;   ///< frames inside the reference's time span (and [from, to])
};

/// `coordinate` of every frame (time = stamp - epoch, s) against `column` of `ref` interpolated
/// linearly at that time, over the frames with from <= time <= to inside ref's time span. At the
/// reference's own sample times (a simulator's truth at the frame grid) that is its row.
inline ColumnError againstTable(const std::vector<rtmsk::Kinematics>& frames,
                                const rtmsk::io::Table& ref, const std::string& coordinate,
                                const std::string& column, double epoch, double from = -1e300,
                                double to = 1e300) {
  ColumnError e;
  if (frames.empty() || ref.rows() < 2) return e;
  const int k = indexOf(frames.front().names, coordinate);
  const int c = ref.find(column);
  if (k < 0 || c < 0) return e;
  double sum = 0;
  for (const auto& m : frames) {
    const double t = m.header.stamp.toSec() - epoch;
    if (t < std::max(from, ref.time.front()) || t > std::min(to, ref.time.back())) continue;
    const double expected = valueAt(ref, static_cast<std::size_t>(c), t);
    const double d = m.q[static_cast<std::size_t>(k)] * 180 / M_PI - expected;
    sum += d * d, e.max = std::max(e.max, std::abs(d)), ++e.frames;
  }
  e.rms = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, e.frames)));
  return e;
}

/// Two streams of the same inputs matched by stamp.
struct StreamDiff {
  std::size_t common = 0, only_a = 0, only_b = 0;     ///< frames with a stamp in both / one
  std::size_t near_gaps = 0;                          ///< frames of `a` left out (below)
  double max_abs_q = 0;                               ///< rad, over every coordinate of `common`
  double first_a = 0, first_b = 0, first_common = 0;  ///< s: first stamps
};

/// The gaps of `a`: (stamp before, stamp after) of consecutive frames more than 1.5 of its
/// median step apart (grid times it skipped).
inline std::vector<std::pair<double, double>> gapsOf(const std::vector<rtmsk::Kinematics>& a) {
  std::vector<double> t, step;
  for (const auto& m : a) t.push_back(m.header.stamp.toSec());
  for (std::size_t i = 1; i < t.size(); ++i) step.push_back(t[i] - t[i - 1]);
  std::vector<std::pair<double, double>> gaps;
  if (step.empty()) return gaps;
  std::vector<double> sorted = step;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < step.size(); ++i)
    if (step[i] > 1.5 * median) gaps.emplace_back(t[i], t[i + 1]);
  return gaps;
}

/// The frames of `a` and `b` with equal stamps (to 1 us) and their largest q difference. With
/// `gap_span` > 0 the frames of `a` within gap_span s of a gap in `a` (a grid time it skipped)
/// are left out (counted in near_gaps): a live ik_node skips a set whose sensors arrive later
/// than its ~missing_timeout (by design: live does not wait; a replay waits 0.5 s), and every
/// frame whose filter window holds that grid time then has other inputs than the replay's.
inline StreamDiff compareStreams(const std::vector<rtmsk::Kinematics>& a,
                                 const std::vector<rtmsk::Kinematics>& b, double gap_span = 0) {
  StreamDiff d;
  std::map<long long, const rtmsk::Kinematics*> by_stamp;
  for (const auto& m : b) by_stamp[std::llround(m.header.stamp.toSec() * 1e6)] = &m;
  if (!a.empty()) d.first_a = a.front().header.stamp.toSec();
  if (!b.empty()) d.first_b = b.front().header.stamp.toSec();
  const auto gaps = gap_span > 0 ? gapsOf(a) : std::vector<std::pair<double, double>>{};
  for (const auto& m : a) {
    const double t = m.header.stamp.toSec();
    if (std::any_of(gaps.begin(), gaps.end(), [&](const auto& g) {
          return t >= g.first - gap_span && t <= g.second + gap_span;
        })) {
      ++d.near_gaps;
      continue;
    }
    const auto it = by_stamp.find(std::llround(t * 1e6));
    if (it == by_stamp.end() || it->second->q.size() != m.q.size()) {
      ++d.only_a;
      continue;
    }
    if (d.common++ == 0) d.first_common = t;
    for (std::size_t i = 0; i < m.q.size(); ++i) {
      d.max_abs_q = std::max(d.max_abs_q, std::abs(m.q[i] - it->second->q[i]));
    }
  }
  d.only_b = b.size() - d.common;
  return d;
}

/// Prints and expects: two streams of the same inputs have equal q (within `tolerance` rad) on
/// the frames both have, and those are at least 90 % of `a`'s compared frames (all but those
/// near its gaps with `gap_span` > 0: compareStreams; at most a quarter of `a` left out).
/// Times printed relative to `epoch`.
inline StreamDiff expectSameStream(const char* label, const std::vector<rtmsk::Kinematics>& a,
                                   const std::vector<rtmsk::Kinematics>& b, double epoch,
                                   double tolerance, double gap_span = 0) {
  const StreamDiff d = compareStreams(a, b, gap_span);
  std::printf(
      "%s: %zu common frames (first at %.3f s; first frames at %.3f and %.3f s), %zu and %zu "
      "frames in one only, %zu left out near gaps of the first, largest q difference %.3g rad\n",
      label, d.common, d.first_common - epoch, d.first_a - epoch, d.first_b - epoch, d.only_a,
      d.only_b, d.near_gaps, d.max_abs_q);
  EXPECT_GT(d.common, (a.size() - d.near_gaps) * 9 / 10) << label;
  EXPECT_LE(d.near_gaps, a.size() / 4) << label;
  EXPECT_LE(d.max_abs_q, tolerance) << label;
  return d;
}

/// Expects that a replay's kinematics.sto (rtmsk_bag_to_sto) holds the frames `kin`: as many rows,
/// in degrees, trial time (stamp - epoch), `coordinate` of the first row as the first frame's.
inline void expectStoOfFrames(const std::string& file, const std::vector<rtmsk::Kinematics>& kin,
                              double epoch, const std::string& coordinate) {
  const rtmsk::io::Table t = rtmsk::io::readStorage(file);
  EXPECT_TRUE(t.in_degrees) << file;
  ASSERT_EQ(t.rows(), kin.size()) << file;
  ASSERT_FALSE(kin.empty());
  const int k = indexOf(kin.front().names, coordinate);
  ASSERT_GE(k, 0) << coordinate;
  EXPECT_NEAR(t.time.front(), kin.front().header.stamp.toSec() - epoch, 1e-6) << file;
  EXPECT_NEAR(t.at(0, t.require(coordinate)), kin.front().q[static_cast<size_t>(k)] * 180 / M_PI,
              1e-6)
      << file;
}

}  // namespace rtmsk::test
