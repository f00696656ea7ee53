// The force-plate source end to end (full_chain.launch wrench_source:=forceplates): record the
// simulators with forceplate_sim streaming the Gait2354 trial's plates (forceplate/<n>/wrench,
// world frame) instead of the insoles, replay the bag through the processing nodes with
// `--sto`, and compare the chain's inverse_dynamics.sto with OpenSim's offline ID of the same
// trial (OutputReference/ResultsInverseDynamics/inverse_dynamics.sto), and again with ik_node's
// former default filter (filter:=local_polynomial) for comparison: sagittal hip, knee and
// ankle RMS over the walking part of the first pass (trial time 0.62 s to the trial's end less
// the kinematics filter's delay: a later frame's filter window reaches past the trial's end into
// the recording's next pass, which starts again at the first walking pose). What differs from
// OpenSim: the kinematics (IMU orientations through ik_node's IK and real-time filter instead of
// marker IK with a 6 Hz zero-phase low-pass) and the pelvis translations, which the IMUs'
// orientations do not observe (their accelerations come from the pelvis IMU's accelerometer,
// ik_node ~root_accelerometer; the simulator registers the plates to the chain's world,
// forceplate_sim_node.h).
#include <gtest/gtest.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rtmsk/Kinematics.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "bag_test_support.h"
#include "kinematics_test_support.h"
#include "rtmsk/io/data_path.h"
#include "rtmsk/io/table.h"

namespace {

namespace fs = std::filesystem;
using rtmsk::test::run;
const char* kTrial = "opensim-models/Pipelines/Gait2354_Simbody/OutputReference/";

/// The kinematics filter's delay (s) that ik_node states in the /kinematics of a replay's bag.
double filterDelay(const std::string& out_bag) {
  rosbag::Bag bag(out_bag, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/kinematics"));
  for (const rosbag::MessageInstance& m : view)
    if (const auto k = m.instantiate<rtmsk::Kinematics>()) return k->delay;
  return -1;
}

/// Sagittal moments' RMS (N m) of a replay's inverse_dynamics.sto against OpenSim's ID over the
/// walking part of the first pass whose filter windows hold this trial only: trial time 0.62 s
/// to the trial's end less `delay` (later frames' windows reach into the recording's next pass,
/// which starts again at the first walking pose); `to_end`: up to the trial's end instead.
std::map<std::string, double> sagittalRms(const std::string& sto, double epoch, double delay,
                                          bool to_end, size_t* frames) {
  const rtmsk::io::Table id = rtmsk::io::readStorage(sto);
  const rtmsk::io::Table ref = rtmsk::io::readStorage(
      rtmsk::io::dataFile(std::string(kTrial) + "ResultsInverseDynamics/inverse_dynamics.sto"));
  const double t_end = ref.time.back() - (to_end ? 0.0 : delay);
  std::map<std::string, double> rms;
  for (const char* joint : {"hip_flexion", "knee_angle", "ankle_angle"}) {
    for (const char* side : {"_r", "_l"}) {
      const std::string col = std::string(joint) + side + "_moment";
      const size_t ours = id.require(col), theirs = ref.require(col);
      double sum = 0;
      size_t count = 0;
      for (size_t r = 0; r < id.rows(); ++r) {
        const double t = id.time[r] > 1e8 ? id.time[r] - epoch : id.time[r];
        if (t < 0.62 || t > t_end + 1e-6) continue;
        const double e = id.at(r, ours) - rtmsk::test::valueAt(ref, theirs, t);
        sum += e * e;
        ++count;
      }
      rms[col] = count ? std::sqrt(sum / static_cast<double>(count)) : INFINITY;
      *frames = count;
    }
  }
  return rms;
}

TEST(ForceplateReplay, ChainIdEqualsOpenSimsOfflineId) {
  const std::string root = ros::package::getPath("rtmsk");
  ASSERT_FALSE(root.empty()) << "package rtmsk not found (source devel/setup.bash)";
  ASSERT_NO_THROW(rtmsk::io::dataRoot()) << "reference data missing: set RTMSK_DATA";
  const fs::path dir =
      fs::temp_directory_path() / ("rtmsk_forceplate_replay_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string sensors = (dir / "sensors.bag").string(), out = (dir / "out.bag").string();
  const std::string env =
      "ROS_MASTER_URI=http://localhost:" + std::to_string(12000 + getpid() % 4000) +
      " ROS_HOME=" + dir.string() + " ";
  const std::string args = " wrench_source:=forceplates subject:=gait2354";
  const std::string record_log = (dir / "record.log").string();
  ASSERT_EQ(run(env + root + "/scripts/record_sensors " + sensors + " 8" + args +
                " ximu3_config:=" + root + "/test/ros/pipeline_ximu3_b.yaml > " + record_log +
                " 2>&1; rc=$?; cat " + record_log + "; exit $rc"),
            0);
  // The simulators' epoch as the recorder reports it (then the .sto times are stamps).
  const double epoch = rtmsk::test::epochFromRecordLog(record_log);
  ASSERT_GT(epoch, 0) << "no epoch in " << record_log;
  ASSERT_EQ(run(env + root + "/scripts/replay_bag " + sensors + " --out " + out + " --sto " +
                (dir / "sto").string() + args),
            0);
  // The sensor bag: both plates, no insoles.
  std::map<std::string, size_t> n;
  {
    rosbag::Bag bag(sensors, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) ++n[m.getTopic()];
  }
  std::printf("sensor bag: forceplate/1 %zu, forceplate/2 %zu, insole/left %zu samples\n",
              n["/forceplate/1/wrench"], n["/forceplate/2/wrench"], n["/insole/left"]);
  EXPECT_GT(n["/forceplate/1/wrench"], 400u);
  EXPECT_GT(n["/forceplate/2/wrench"], 400u);
  EXPECT_EQ(n["/insole/left"] + n["/insole/left/wrench"], 0u) << "insoles with forceplates";

  // The same recording through ik_node's former default filter (local polynomial, window 0.3 s,
  // degree 4, 0.1 s behind): the filter was what kept the hips above 4 N m.
  const std::string out_lp = (dir / "out_lp.bag").string();
  ASSERT_EQ(run(env + root + "/scripts/replay_bag " + sensors + " --out " + out_lp + " --sto " +
                (dir / "sto_lp").string() + args + " filter:=local_polynomial"),
            0);
  const double delay = filterDelay(out), delay_lp = filterDelay(out_lp);
  ASSERT_GE(delay, 0.0) << "no /kinematics in " << out;
  ASSERT_NEAR(delay_lp, delay, 1e-9) << "the two filters' delays";
  size_t count = 0, count_end = 0, count_lp = 0;
  const std::string sto = (dir / "sto/inverse_dynamics.sto").string();
  const auto rms = sagittalRms(sto, epoch, delay, false, &count);
  const auto rms_end = sagittalRms(sto, epoch, delay, true, &count_end);
  const auto rms_lp =
      sagittalRms((dir / "sto_lp/inverse_dynamics.sto").string(), epoch, delay, false, &count_lp);
  ASSERT_GT(count, 80u) << "inverse_dynamics.sto misses the walking part";
  ASSERT_GT(count_lp, 80u) << "the local polynomial's inverse_dynamics.sto misses the walking part";
  std::printf(
      "trial time 0.62 s to the trial's end less the filter's delay %.0f ms: %zu frames; to the "
      "trial's end (the loop's seam in the last frames' windows) %zu frames\n",
      delay * 1e3, count, count_end);
  // Sagittal joints: hip, knee, ankle (N m RMS). Issue 13 asks 4 N m for each. Measured with
  // ik_node's 6 Hz lowpass_smooth (100 ms) and the pelvis accelerometer: hip 1.5 / 1.7, knee
  // 1.1 / 1.2, ankle 0.5 / 0.5; the local polynomial: hip 3.6 / 5.0 (README "Force plates as the
  // wrench source").
  const std::map<std::string, double> bound{
      {"hip_flexion", 3.0}, {"knee_angle", 2.5}, {"ankle_angle", 1.0}};
  for (const auto& [joint, b] : bound) {
    for (const char* side : {"_r", "_l"}) {
      const std::string col = joint + side + "_moment";
      std::printf(
          "%-20s RMS vs OpenSim's ID %.2f N m (bound %.1f); to the trial's end %.2f; local "
          "polynomial %.2f\n",
          col.c_str(), rms.at(col), b, rms_end.at(col), rms_lp.at(col));
      EXPECT_LT(rms.at(col), b) << col;
    }
  }
  EXPECT_GT(rms_lp.at("hip_flexion_l_moment"), 4.0) << "the former filter's left hip";
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
