// setup:=lower_body on a bag (issue 12: every setup runs on simulators, on a bag and on
// hardware), on a master of its own: `./rtmsk record` of full_chain.launch setup:=lower_body
// (the x-IMU3 simulators only, Gait2354 walk1, no insoles) with the live ik_node running
// (processing:=true), then `./rtmsk replay --sto` with setup:=lower_body (ik_node only):
//  * the sensor bag holds the 8 imu/* topics at 100 Hz and no insole topic (IMUs only);
//  * the replay publishes /kinematics on most of the recording's 100 Hz grid and no /dynamics or
//    /muscle_states (no ID/SO node started), and its readiness check passed without so_node;
//  * the replay equals the live chain on the frames both have (the same samples through the same
//    ik_node) within 1e-9 rad;
//  * kinematics.sto holds those frames (trial time, degrees) and knee_angle_r on the first pass of
//    the trial matches OpenSim's subject01_walk1_ik.mot within 5 deg RMS (test_record_replay's
//    bound for the same IMU path).
#include <gtest/gtest.h>
#include <ros/package.h>
#include <rtmsk/Kinematics.h>
#include <std_msgs/Float64.h>
#include <unistd.h>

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

constexpr double kSameTolerance = 1e-9;  // rad: the same inputs, the same IK
constexpr double kFilterSpan = 0.35;     // s: ik_node's 100 Hz filter memory (31 samples) + 1
const char* kReference =
    "opensim-models/Pipelines/Gait2354_Simbody/OutputReference/subject01_walk1_ik.mot";

std::map<std::string, size_t> topicCounts(const std::string& path) {
  std::map<std::string, size_t> n;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  for (const rosbag::MessageInstance& m : view) ++n[m.getTopic()];
  return n;
}

/// IMUs only in the sensor bag, kinematics only in the replay's.
void checkTopics(const std::string& sensors, const std::string& out, double seconds) {
  auto in = topicCounts(sensors), o = topicCounts(out);
  for (const char* b :
       {"pelvis", "femur_r", "tibia_r", "calcn_r", "femur_l", "tibia_l", "calcn_l", "torso"}) {
    EXPECT_GT(in[std::string("/imu/") + b], static_cast<size_t>(seconds * 100 * 0.9)) << b;
  }
  size_t insole = 0;
  for (const auto& [topic, count] : in) insole += topic.rfind("/insole", 0) == 0 ? count : 0;
  std::printf("sensors.bag: imu/pelvis %zu samples, %zu insole messages, %zu live kinematics\n",
              in["/imu/pelvis"], insole, in["/kinematics"]);
  std::printf("out.bag: kinematics %zu, dynamics %zu, muscle_states %zu\n", o["/kinematics"],
              o["/dynamics"], o["/muscle_states"]);
  EXPECT_EQ(insole, 0u) << "lower_body records no insoles";
  EXPECT_GT(o["/kinematics"], static_cast<size_t>(seconds * 100 * 0.6));
  EXPECT_EQ(o["/dynamics"] + o["/muscle_states"], 0u) << "lower_body runs no ID/SO";
}

TEST(LowerBodyReplay, KinematicsOnlyAsTheLiveChain) {
  const std::string root = ros::package::getPath("rtmsk");
  ASSERT_FALSE(root.empty()) << "package rtmsk not found (source devel/setup.bash)";
  ASSERT_NO_THROW(rtmsk::io::dataRoot()) << "reference data missing: set RTMSK_DATA";
  const fs::path dir = rtmsk::test::freshTestDir("rtmsk_lower_body_replay");
  const std::string env = rtmsk::test::ownMasterEnv(dir.string(), 24000);
  const std::string sensors = (dir / "sensors.bag").string(), out = (dir / "out.bag").string();
  const double seconds = 6.0;
  ASSERT_EQ(rtmsk::test::recordSensors(env, sensors, seconds,
                                       "setup:=lower_body processing:=true subject:=gait2354 "
                                       "ximu3_config:=" +
                                           root + "/test/ros/pipeline_ximu3_b.yaml"),
            0);
  ASSERT_EQ(rtmsk::test::replayBag(
                env, sensors, out,
                "--sto " + (dir / "sto").string() + " setup:=lower_body subject:=gait2354"),
            0);
  checkTopics(sensors, out, seconds);
  const auto epochs = readTopic<std_msgs::Float64>(sensors, "/rtmsk_sim/epoch");
  ASSERT_FALSE(epochs.empty()) << "no /rtmsk_sim/epoch in the sensor bag";
  const double epoch = epochs.front().data;
  const auto live = readTopic<rtmsk::Kinematics>(sensors, "/kinematics");
  const auto replay = readTopic<rtmsk::Kinematics>(out, "/kinematics");
  ASSERT_FALSE(replay.empty());

  // The live chain skips a set whose IMUs arrive > 0.1 s late (a loaded machine; the replay
  // waits 0.5 s): the frames whose filter windows (0.31 s) hold such a grid time are left out.
  rtmsk::test::expectSameStream("live vs replay", live, replay, epoch, kSameTolerance, kFilterSpan);

  const rtmsk::io::Table ref = rtmsk::io::readStorage(rtmsk::io::dataFile(kReference));
  // the first pass of the trial, once the filter has settled (as test_record_replay)
  const rtmsk::test::ColumnError e = rtmsk::test::againstTable(
      replay, ref, "knee_angle_r", "knee_angle_r", epoch, ref.time.front() + 0.22);
  std::printf("replay knee_angle_r vs subject01_walk1_ik.mot: RMS %.2f deg over %zu frames\n",
              e.rms, e.frames);
  EXPECT_GT(e.frames, 50u) << "kinematics times are not trial times";
  EXPECT_LT(e.rms, 5.0);
  rtmsk::test::expectStoOfFrames((dir / "sto" / "kinematics.sto").string(), replay, epoch,
                                 "knee_angle_r");
  EXPECT_FALSE(fs::exists(dir / "sto" / "inverse_dynamics.sto")) << "no dynamics to write";
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
