// A model other than the paper's through the whole chain, by its subject profile alone
// (config/subjects/gait10dof18musc.yaml: opensim-models' planar Gait10dof18musc, 10 coordinates,
// 18 Millard muscles, its walking trial and force plates; no code of the chain names it). On a
// master of its own: `./rtmsk record` + `./rtmsk replay --sto`, once with the trial's force plates
// (wrench_source:=forceplates) and once with the default simulated insoles:
//  * plates: the chain's joint angles against OpenSim's IK of the trial
//    (OutputReference/IK/subject01_walk_IK.mot), and its inverse_dynamics.sto against the offline
//    tool on the trial's own ID setup (`rtmsk_run_tool OutputReference/ID/walk_Setup_ID.xml`: the
//    live chain equals the offline tools; the remaining difference is the IMU kinematics);
//  * insoles (realistic, estimated shear): every frame of the walking part solved by SO, and the
//    sagittal torques within bounds of the plates' offline ID (issue 13's insole numbers, as
//    measured on Gait2354).
// Trial time 0.4 s (the filter settled after the static pose) to the trial's end less the
// filter's 0.1 s delay and a frame (later frames' windows reach into the recording's next pass).
#include <gtest/gtest.h>
#include <rtmsk/Kinematics.h>
#include <rtmsk/MuscleStates.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bag_test_support.h"
#include "kinematics_test_support.h"
#include "rtmsk/io/data_path.h"
#include "rtmsk/io/table.h"

namespace {

namespace fs = std::filesystem;
using rtmsk::test::readTopic;
using rtmsk::test::run;

const std::string kPipeline = "opensim-models/Pipelines/Gait10dof18musc/OutputReference/";
constexpr double kFrom = 0.4, kTo = 2.5 - 0.1 - 0.011;  // s of trial time (see above)

/// RMS and max of `column` of `ours` (time = stamp - epoch when it is a stamp) against `ref` at
/// each row's time, over the rows with kFrom <= time <= kTo inside ref's span.
rtmsk::test::ColumnError tableError(const rtmsk::io::Table& ours, const rtmsk::io::Table& ref,
                                    const std::string& column, double epoch) {
  rtmsk::test::ColumnError e;
  const size_t a = ours.require(column), b = ref.require(column);
  double sum = 0;
  for (size_t r = 0; r < ours.rows(); ++r) {
    const double t = ours.time[r] > 1e8 ? ours.time[r] - epoch : ours.time[r];
    if (t < kFrom || t > kTo || t < ref.time.front() || t > ref.time.back()) continue;
    const double d = ours.at(r, a) - rtmsk::test::valueAt(ref, b, t);
    sum += d * d, e.max = std::max(e.max, std::abs(d)), ++e.frames;
  }
  e.rms = e.frames ? std::sqrt(sum / static_cast<double>(e.frames)) : INFINITY;
  return e;
}

class OtherModel : public testing::Test {
 protected:
  // The offline tool on the trial's own ID setup, once for both tests (outputs into a folder of
  // this run: the data folder may be read-only).
  static void SetUpTestSuite() {
    offline_dir_ = rtmsk::test::freshTestDir("rtmsk_other_model_offline");
    if (run("rosrun rtmsk rtmsk_run_tool " +
            rtmsk::io::dataFile(kPipeline + "ID/walk_Setup_ID.xml") + " --output-dir " +
            offline_dir_.string()) == 0)
      offline_id_ = rtmsk::io::readStorage((offline_dir_ / "subject01_walk_ID.sto").string());
  }
  static void TearDownTestSuite() { fs::remove_all(offline_dir_); }

  void SetUp() override {
    root_ = ros::package::getPath("rtmsk");
    ASSERT_FALSE(root_.empty()) << "package rtmsk not found (source devel/setup.bash)";
    ASSERT_NO_THROW(rtmsk::io::dataRoot()) << "reference data missing: set RTMSK_DATA";
    ASSERT_GT(offline_id_.rows(), 100u) << "the offline ID failed (see its output above)";
    dir_ = rtmsk::test::freshTestDir("rtmsk_other_model");
    env_ = rtmsk::test::ownMasterEnv(dir_.string(), 28000);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Records 7 s of the simulators with `args`, replays the bag with `--sto`; the epoch.
  double recordAndReplay(const std::string& name, const std::string& args) {
    const std::string bag = (dir_ / (name + ".bag")).string(),
                      log = (dir_ / (name + "_record.log")).string();
    const std::string all = " subject:=gait10dof18musc ximu3_config:=" + root_ +
                            "/test/ros/pipeline_ximu3_b.yaml " + args;
    EXPECT_EQ(run(env_ + root_ + "/scripts/record_sensors " + bag + " 7" + all + " > " + log +
                  " 2>&1; rc=$?; cat " + log + "; exit $rc"),
              0);
    EXPECT_EQ(rtmsk::test::replayBag(env_, bag, (dir_ / (name + "_out.bag")).string(),
                                     "--sto " + (dir_ / (name + "_sto")).string() + all),
              0);
    return rtmsk::test::epochFromRecordLog(log);
  }

  std::string root_, env_;
  fs::path dir_;
  static fs::path offline_dir_;
  static rtmsk::io::Table offline_id_;
};
fs::path OtherModel::offline_dir_;
rtmsk::io::Table OtherModel::offline_id_;

const std::vector<std::string> kRotations{"pelvis_tilt",   "hip_flexion_r",   "knee_angle_r",
                                          "ankle_angle_r", "hip_flexion_l",   "knee_angle_l",
                                          "ankle_angle_l", "lumbar_extension"};
const std::vector<std::string> kSagittal{"hip_flexion", "knee_angle", "ankle_angle"};

TEST_F(OtherModel, WithPlatesTheChainEqualsTheOfflineTools) {
  const double epoch = recordAndReplay("plates", "wrench_source:=forceplates");
  ASSERT_GT(epoch, 0) << "no epoch in the recorder's log";
  const auto kin = readTopic<rtmsk::Kinematics>((dir_ / "plates_out.bag").string(), "/kinematics");
  ASSERT_GT(kin.size(), 300u);
  EXPECT_EQ(kin.front().names.size(), 10u) << "Gait10dof18musc has 10 coordinates";
  // Joint angles against OpenSim's IK (measured 0.13-0.73 deg RMS).
  const rtmsk::io::Table ik =
      rtmsk::io::readStorage(rtmsk::io::dataFile(kPipeline + "IK/subject01_walk_IK.mot"));
  for (const std::string& c : kRotations) {
    const auto e = rtmsk::test::againstTable(kin, ik, c, c, epoch, kFrom, kTo);
    std::printf("%-18s vs OpenSim's IK: RMS %.2f deg, max %.2f deg, %zu frames\n", c.c_str(), e.rms,
                e.max, e.frames);
    EXPECT_GT(e.frames, 150u) << c;
    EXPECT_LT(e.rms, 1.5) << c;
  }
  // The chain's ID against the offline tool's (measured hip 1.5 / 1.6, knee 1.0 / 1.2, ankle
  // 0.4 / 0.4, lumbar 1.4 N m RMS).
  const rtmsk::io::Table id =
      rtmsk::io::readStorage((dir_ / "plates_sto/inverse_dynamics.sto").string());
  std::vector<std::string> columns{"lumbar_extension_moment", "pelvis_tilt_moment"};
  for (const std::string& j : kSagittal)
    for (const char* side : {"_r", "_l"}) columns.push_back(j + side + "_moment");
  for (const std::string& c : columns) {
    const auto e = tableError(id, offline_id_, c, epoch);
    std::printf("%-24s vs the offline ID: RMS %.2f N m, max %.2f, %zu frames\n", c.c_str(), e.rms,
                e.max, e.frames);
    EXPECT_GT(e.frames, 150u) << c;
    EXPECT_LT(e.rms, c.rfind("ankle", 0) == 0 ? 1.0 : 3.0) << c;
  }
}

TEST_F(OtherModel, WithInsolesEveryFrameIsSolved) {
  const double epoch = recordAndReplay("insoles", "");
  ASSERT_GT(epoch, 0) << "no epoch in the recorder's log";
  const auto ms =
      readTopic<rtmsk::MuscleStates>((dir_ / "insoles_out.bag").string(), "/muscle_states");
  size_t walking = 0, solved = 0;
  double soleus_peak = 0;
  for (const auto& m : ms) {
    const double t = m.header.stamp.toSec() - epoch;
    if (t < kFrom || t > kTo) continue;
    ++walking;
    if (m.status != rtmsk::MuscleStates::STATUS_CONVERGED &&
        m.status != rtmsk::MuscleStates::STATUS_DEGRADED)
      continue;
    ++solved;
    ASSERT_EQ(m.muscle_names.size(), 18u);
    for (size_t i = 0; i < m.muscle_names.size(); ++i) {
      EXPECT_TRUE(m.activations[i] >= 0.0 && m.activations[i] <= 1.0 + 1e-9) << m.muscle_names[i];
      if (m.muscle_names[i].rfind("soleus", 0) == 0)
        soleus_peak = std::max(soleus_peak, m.activations[i]);
    }
  }
  std::printf("walking part: %zu muscle-states frames, %zu solved; soleus peak activation %.2f\n",
              walking, solved, soleus_peak);
  EXPECT_GT(walking, 150u);
  EXPECT_EQ(solved, walking) << "SO failed on frames of the walking part";
  EXPECT_GT(soleus_peak, 0.2) << "the plantarflexors carry no stance";
  // Sagittal torques with the realistic insoles and estimated shear against the plates' offline
  // ID (measured hip 16.4 / 9.9, knee 11.4 / 11.3, ankle 10.5 / 7.5 N m RMS; Gait2354's
  // pipeline_realistic.test: 18.0 / 10.2, 12.8 / 7.0, 12.9 / 7.3).
  const rtmsk::io::Table id =
      rtmsk::io::readStorage((dir_ / "insoles_sto/inverse_dynamics.sto").string());
  const std::map<std::string, double> bound{
      {"hip_flexion", 22.0}, {"knee_angle", 16.0}, {"ankle_angle", 15.0}};
  for (const auto& [joint, b] : bound) {
    for (const char* side : {"_r", "_l"}) {
      const std::string c = joint + side + "_moment";
      const auto e = tableError(id, offline_id_, c, epoch);
      std::printf("%-24s insoles vs the plates' offline ID: RMS %.2f N m (bound %.0f)\n", c.c_str(),
                  e.rms, b);
      EXPECT_LT(e.rms, b) << c;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
