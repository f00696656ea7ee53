// Faults of the chain (issue 11 item 8), on a master of its own and UDP ports of its own
// (test/ros/pipeline_ximu3_faults.yaml, insole port 18399); run it inside `unshare -n`.
//  * live, driver killed: full_chain.launch (simulators, processing, record:=true) with
//    ximu3_driver killed (SIGKILL) at trial time 3 s; roslaunch respawns it (respawn="true").
//    The chain continues after the outage (kinematics, dynamics and muscle states after it), the
//    driver's diagnostics count the restart ("restarts" 1, its downtime), ik_node's count the
//    gap ("grid times without data").
//  * on replay, faults cut into a recorded sensor bag (./rtmsk record, 9 s):
//    - the insole link silent for 2 s (every /insole/* message received in trial time 3-5 s
//      left out; frames from ~2.6 s need samples that arrive in the cut): id_node times them out,
//      publishes them flagged (Dynamics wrench_timed_out, missing_insoles), counts them in
//      diagnostics ("wrench timeouts" = the flagged frames) and recovers (no flag after the insoles
//      return); no frame lost;
//    - one IMU silent (femur_l's messages of trial time 3-4.5 s left out): IK goes on with the
//      other seven at every grid time (no stamp gap), names femur_l in missing_sensors, counts
//      those sets in diagnostics ("missing sets femur_l"), recovers after;
//    - a replay at 20x on one SO worker (overload): the nodes keep running to the end of the
//      bag (each one's diagnostics after trial time 8 s), every muscle-states frame is solved or
//      published as STATUS_DEADLINE, and every frame so_node accepted is in the output bag (seq
//      0, 1, 2, ... without a hole).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rtmsk/Dynamics.h>
#include <rtmsk/Kinematics.h>
#include <rtmsk/MuscleStates.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Float64.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bag_test_support.h"
#include "rtmsk/io/data_path.h"

namespace {

namespace fs = std::filesystem;
using rtmsk::test::run;

using rtmsk::test::readTopic;

double epochOf(const std::string& path) {
  const auto e = readTopic<std_msgs::Float64>(path, "/rtmsk_sim/epoch");
  return e.empty() ? -1.0 : e.front().data;
}

/// The value `key` of the last /diagnostics status named `name` (NaN if none).
double lastDiagnostic(const std::string& path, const std::string& name, const std::string& key) {
  double value = std::nan("");
  for (const auto& a : readTopic<diagnostic_msgs::DiagnosticArray>(path, "/diagnostics")) {
    for (const auto& s : a.status) {
      if (s.name != name) continue;
      for (const auto& kv : s.values)
        if (kv.key == key) value = std::atof(kv.value.c_str());
    }
  }
  return value;
}

/// The value `key` of the first /diagnostics status named `name` stamped at or after `t` (s).
double diagnosticAt(const std::string& path, const std::string& name, const std::string& key,
                    double t) {
  for (const auto& a : readTopic<diagnostic_msgs::DiagnosticArray>(path, "/diagnostics")) {
    if (a.header.stamp.toSec() < t) continue;
    for (const auto& s : a.status) {
      if (s.name != name) continue;
      for (const auto& kv : s.values)
        if (kv.key == key) return std::atof(kv.value.c_str());
    }
  }
  return std::nan("");
}

/// `in` without the messages `drop(topic, trial time of arrival)` selects.
void cutBag(const std::string& in, const std::string& out, double epoch,
            const std::function<bool(const std::string&, double)>& drop) {
  rosbag::Bag src(in, rosbag::bagmode::Read), dst(out, rosbag::bagmode::Write);
  size_t dropped = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(src)) {
    if (drop(m.getTopic(), m.getTime().toSec() - epoch)) {
      ++dropped;
      continue;
    }
    dst.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
  }
  std::printf("%s: %zu messages left out\n", out.c_str(), dropped);
  ASSERT_GT(dropped, 0u);
}

/// Largest gap between consecutive stamps (s) and where it starts (trial time).
std::pair<double, double> largestGap(const std::vector<double>& stamps, double epoch) {
  double gap = 0, at = 0;
  for (size_t i = 1; i < stamps.size(); ++i) {
    if (stamps[i] - stamps[i - 1] > gap) {
      gap = stamps[i] - stamps[i - 1];
      at = stamps[i - 1] - epoch;
    }
  }
  return {gap, at};
}

template <class M>
std::vector<double> stampsOf(const std::vector<M>& v) {
  std::vector<double> s;
  for (const auto& m : v) s.push_back(m.header.stamp.toSec());
  return s;
}

/// The stamps of every sensor_msgs/Imu message in the bag (all IMU topics together), sorted:
/// a grid time has no data only where all of them are silent.
std::vector<double> allImuStamps(const std::string& path) {
  std::vector<double> s;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TypeQuery("sensor_msgs/Imu"));
  for (const rosbag::MessageInstance& m : view)
    s.push_back(m.instantiate<sensor_msgs::Imu>()->header.stamp.toSec());
  std::sort(s.begin(), s.end());
  return s;
}

class Faults : public testing::Test {
 protected:
  void SetUp() override {
    root_ = ros::package::getPath("rtmsk");
    ASSERT_FALSE(root_.empty()) << "package rtmsk not found (source devel/setup.bash)";
    ASSERT_NO_THROW(rtmsk::io::dataRoot()) << "reference data missing: set RTMSK_DATA";
    dir_ = fs::temp_directory_path() / ("rtmsk_faults_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    env_ = "ROS_MASTER_URI=http://localhost:" + std::to_string(16000 + getpid() % 4000) +
           " ROS_HOME=" + dir_.string() + " ";
    sensor_args_ = " subject:=gait2354 insole_port:=18399 ximu3_config:=" + root_ +
                   "/test/ros/pipeline_ximu3_faults.yaml";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string replay(const std::string& bag, const std::string& name, const std::string& args) {
    const std::string out = (dir_ / ("out_" + name + ".bag")).string();
    EXPECT_EQ(run(env_ + root_ + "/scripts/replay_bag " + bag + " --out " + out +
                  " subject:=gait2354 " + args),
              0);
    return out;
  }

  std::string root_, env_, sensor_args_;
  fs::path dir_;
};

// The live chain with ximu3_driver killed at trial time 3 s and respawned by roslaunch.
TEST_F(Faults, DriverKilledAndRespawned) {
  const std::string bag = (dir_ / "live.bag").string();
  const std::string script = R"sh(
set -e
# Unbuffered: roslaunch's own lines ("started with pid") reach the log at once (a pipe or file
# makes Python buffer them until exit).
PYTHONUNBUFFERED=1 roslaunch rtmsk full_chain.launch record:=true loop:=true bag:=)sh" +
                             bag + sensor_args_ + R"sh( \
  >"$ROS_HOME/live.log" 2>&1 &
launch=$!
pub=""
# On every exit (a failed step too) the chain stops: it must not meet the next test's master.
stop() { [ -z "$pub" ] || kill -INT $pub 2>/dev/null || true; kill -INT $launch 2>/dev/null || true; wait $launch || true; }
trap stop EXIT
epoch=""
for i in $(seq 1 600); do
  epoch="$(rosparam get /rtmsk_sim/epoch 2>/dev/null || true)"; [ -n "$epoch" ] && break; sleep 0.2
done
[ -n "$epoch" ] || { tail -30 "$ROS_HOME/live.log"; exit 1; }
rostopic pub -l /rtmsk_sim/epoch std_msgs/Float64 "data: $epoch" >/dev/null 2>&1 &
pub=$!
at() { /usr/bin/python3 -c "import time; time.sleep(max(0.0, $epoch + $1 - time.time()))"; }
# its pid from roslaunch's output (rosnode info takes seconds on a loaded machine)
pid=""
for i in $(seq 1 150); do
  pid="$(grep -a -o 'ximu3_driver-[0-9]*\]: started with pid \[[0-9]*' "$ROS_HOME/live.log" |
         tail -1 | grep -o '[0-9]*$' || true)"
  [ -n "$pid" ] && break; sleep 0.2
done
[ -n "$pid" ] || { echo "no ximu3_driver pid in $ROS_HOME/live.log"; tail -30 "$ROS_HOME/live.log"; exit 1; }
at 3
kill -KILL "$pid"
echo "killed ximu3_driver (pid $pid) at trial time 3 s"
# until the respawned driver has registered its start (seconds on a loaded machine), then 6 s
for i in $(seq 1 300); do
  [ "$(rosparam get /ximu3_driver/starts 2>/dev/null)" = 2 ] && break; sleep 0.2
done
sleep 6
trap - EXIT
stop
for i in $(seq 1 50); do [ -f )sh" +
                             bag + R"sh( ] && break; sleep 0.2; done
)sh";
  const fs::path sh = dir_ / "live.sh";
  {
    std::FILE* f = std::fopen(sh.c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs(script.c_str(), f);
    std::fclose(f);
  }
  ASSERT_EQ(run(env_ + "bash " + sh.string()), 0);
  const double epoch = epochOf(bag);
  ASSERT_GT(epoch, 0) << "no /rtmsk_sim/epoch in " << bag;
  const auto kin = readTopic<rtmsk::Kinematics>(bag, "/kinematics");
  const auto ms = readTopic<rtmsk::MuscleStates>(bag, "/muscle_states");
  const auto [gap, at] = largestGap(stampsOf(kin), epoch);
  // The sensor stream's own outage (the kinematics resume a filter window later).
  const auto [imu_gap, imu_at] =
      largestGap(stampsOf(readTopic<sensor_msgs::Imu>(bag, "/imu/pelvis")), epoch);
  // Where every IMU was silent (the driver restarts its sensors one after the other, so the
  // first of them may resume before pelvis): the grid times ik_node cannot fill.
  const auto [all_gap, all_at] = largestGap(allImuStamps(bag), epoch);
  size_t kin_after = 0, ms_after = 0;
  for (const auto& k : kin) kin_after += k.header.stamp.toSec() - epoch > at + gap;
  for (const auto& m : ms) {
    ms_after += m.header.stamp.toSec() - epoch > at + gap &&
                m.status != rtmsk::MuscleStates::STATUS_DEADLINE;
  }
  const double restarts = lastDiagnostic(bag, "ximu3_driver: pelvis", "restarts");
  const double downtime =
      lastDiagnostic(bag, "ximu3_driver: pelvis", "downtime of the last restart (s)");
  const double grid_gap =
      lastDiagnostic(bag, "ik_node: inverse kinematics", "grid times without data");
  std::printf(
      "driver killed: imu/pelvis gap %.2f s from trial time %.2f s, kinematics gap %.2f s; "
      "after it %zu kinematics, %zu solved muscle-states frames; ximu3_driver restarts %.0f "
      "(downtime %.2f s); every IMU silent %.2f s from %.2f s; ik_node grid times without data "
      "%.0f\n",
      imu_gap, imu_at, gap, kin_after, ms_after, restarts, downtime, all_gap, all_at, grid_gap);
  EXPECT_NEAR(imu_at, 3.0, 0.5) << "the outage is not where the driver was killed";
  EXPECT_GT(gap, 0.3);
  EXPECT_LT(gap, 5.0) << "the driver did not come back";
  EXPECT_GT(kin_after, 300u) << "kinematics did not resume after the restart";
  EXPECT_GT(ms_after, 300u) << "muscle states did not resume after the restart";
  EXPECT_EQ(restarts, 1.0);
  EXPECT_GT(downtime, 0.0);
  EXPECT_NEAR(all_at, imu_at, 0.1) << "the IMUs did not stop together";
  // 100 Hz grid: the grid times strictly inside the silence of every IMU. The bag is an
  // imperfect witness of what ik_node received: the killed driver's last messages may still be
  // queued for one subscriber and not the other, and after the respawn each subscriber connects
  // to the new publisher in its own time (on a loaded machine the recorder up to ~0.2 s after
  // ik_node: CI saw 109 grid times against a 1.20 s silence in the bag). So the count is bounded
  // from below by the bag's silence less 0.3 s, and from above by the gap in ik_node's own
  // output (a grid time without data publishes nothing).
  EXPECT_GE(grid_gap, 100 * all_gap - 30) << "ik_node did not count the gap";
  EXPECT_LE(grid_gap, 100 * gap + 1) << "ik_node counted grid times it published";
}

// Faults cut into a recorded bag, replayed: insoles silent 2 s, one IMU silent, 20x.
TEST_F(Faults, Replay) {
  const std::string sensors = (dir_ / "sensors.bag").string();
  ASSERT_EQ(run(env_ + root_ + "/scripts/record_sensors " + sensors + " 9" + sensor_args_), 0);
  const double epoch = epochOf(sensors);
  ASSERT_GT(epoch, 0);
  const std::string quiet_insoles = (dir_ / "insoles_silent.bag").string(),
                    quiet_imu = (dir_ / "femur_l_silent.bag").string();
  cutBag(sensors, quiet_insoles, epoch, [](const std::string& topic, double t) {
    return topic.rfind("/insole/", 0) == 0 && t >= 3.0 && t < 5.0;
  });
  cutBag(sensors, quiet_imu, epoch, [](const std::string& topic, double t) {
    return topic == "/imu/femur_l" && t >= 3.0 && t < 4.5;
  });
  if (HasFatalFailure()) return;

  {  // the insole link silent for 2 s
    const std::string out = replay(quiet_insoles, "insoles_silent", "");
    const auto kin = readTopic<rtmsk::Kinematics>(out, "/kinematics");
    const auto dyn = readTopic<rtmsk::Dynamics>(out, "/dynamics");
    size_t flagged = 0, missing = 0, after = 0, flagged_after = 0;
    for (const auto& d : dyn) {
      const double t = d.header.stamp.toSec() - epoch;
      flagged += d.wrench_timed_out;
      missing += !d.missing_insoles.empty();
      if (d.wrench_timed_out && t < 6.0) {
        // (insole samples arrive up to ~0.4 s after the frame they belong to: 0.1 s stamp lag,
        // 0.1 s link latency, bursts)
        EXPECT_GT(t, 2.5) << "a frame timed out before the silence";
        EXPECT_GE(d.missing_insoles.size(), 1u) << "timed-out frame at " << t;
      }
      // after the silence, to 1 s before the bag's end (the last frames' insole samples are
      // not in the bag: they time out in the drain)
      if (t > 5.2 && t < 8.0) {
        ++after;
        flagged_after += d.wrench_timed_out || !d.missing_insoles.empty();
      }
    }
    // id_node's count at trial time 6.5 s: every frame of the silence is out, none of the end.
    const double counted =
        diagnosticAt(out, "id_node: inverse dynamics", "wrench timeouts", epoch + 6.5);
    size_t flagged_silence = 0;
    for (const auto& d : dyn)
      flagged_silence += d.wrench_timed_out && d.header.stamp.toSec() - epoch < 6.0;
    std::printf(
        "insoles silent 2 s: %zu kinematics, %zu dynamics frames; %zu timed out and flagged "
        "(%zu in the silence), %zu without insole data; id_node wrench timeouts %.0f at 6.5 s; "
        "%zu frames after the insoles returned (to 8 s), %zu of them flagged\n",
        kin.size(), dyn.size(), flagged, flagged_silence, missing, counted, after, flagged_after);
    EXPECT_EQ(dyn.size(), kin.size()) << "frames lost in id_node";
    EXPECT_GT(flagged_silence, 150u);
    EXPECT_EQ(counted, static_cast<double>(flagged_silence));
    EXPECT_GT(after, 200u);
    EXPECT_EQ(flagged_after, 0u) << "no recovery after the insoles returned";
  }
  {  // one IMU silent
    const std::string out = replay(quiet_imu, "femur_l_silent", "");
    const auto kin = readTopic<rtmsk::Kinematics>(out, "/kinematics");
    size_t flagged = 0, outside = 0, after = 0;
    for (const auto& k : kin) {
      const double t = k.header.stamp.toSec() - epoch;
      const bool femur = std::find(k.missing_sensors.begin(), k.missing_sensors.end(), "femur_l") !=
                         k.missing_sensors.end();
      flagged += femur;
      outside += (femur && (t < 2.8 || t > 4.6)) || (!femur && !k.missing_sensors.empty());
      after += t > 4.7;
    }
    const auto [gap, at] = largestGap(stampsOf(kin), epoch);
    const double counted =
        lastDiagnostic(out, "ik_node: inverse kinematics", "missing sets femur_l");
    std::printf(
        "femur_l silent 1.5 s: %zu kinematics frames, %zu name femur_l missing (ik_node "
        "missing sets femur_l %.0f), largest stamp gap %.1f ms, %zu frames after it returned\n",
        kin.size(), flagged, counted, gap * 1e3, after);
    EXPECT_GT(flagged, 120u);
    EXPECT_EQ(outside, 0u) << "frames flagged outside the silence";
    EXPECT_LT(gap, 0.015) << "IK paused at trial time " << at;
    EXPECT_EQ(counted, static_cast<double>(flagged));
    EXPECT_GT(after, 300u);
  }
  {  // 20x, one SO worker: overload
    const std::string out = replay(sensors, "rate20", "--rate 20 workers:=1");
    const auto kin = readTopic<rtmsk::Kinematics>(out, "/kinematics");
    const auto ms = readTopic<rtmsk::MuscleStates>(out, "/muscle_states");
    ASSERT_FALSE(ms.empty());
    size_t holes = 0, deadline = 0, solved = 0;
    for (size_t i = 0; i < ms.size(); ++i) {
      holes += ms[i].seq != i;
      deadline += ms[i].status == rtmsk::MuscleStates::STATUS_DEADLINE;
      solved += ms[i].status == rtmsk::MuscleStates::STATUS_CONVERGED;
      if (ms[i].status == rtmsk::MuscleStates::STATUS_DEADLINE)
        EXPECT_TRUE(ms[i].activations.empty());
    }
    const double published = lastDiagnostic(out, "so_node: static optimization", "published"),
                 missed = lastDiagnostic(out, "so_node: static optimization", "deadline missed"),
                 dropped =
                     lastDiagnostic(out, "so_node: static optimization", "dropped (pool full)");
    const double end = ms.back().header.stamp.toSec() - epoch,
                 kin_end = kin.back().header.stamp.toSec() - epoch;
    std::printf(
        "20x: %zu kinematics, %zu muscle-states frames (%zu solved, %zu deadline misses), seq "
        "holes %zu; so_node published %.0f, missed %.0f, dropped %.0f; last frame at trial "
        "time %.2f s (kinematics %.2f s)\n",
        kin.size(), ms.size(), solved, deadline, holes, published, missed, dropped, end, kin_end);
    const double below =
        lastDiagnostic(out, "ik_node: inverse kinematics", "sets below the minimum (skipped)");
    std::printf("20x: ik_node sets below the minimum %.0f\n", below);
    EXPECT_EQ(holes, 0u) << "muscle-states frames lost";
    EXPECT_EQ(solved + deadline, ms.size()) << "frames neither solved nor reported missed";
    EXPECT_GT(end, kin_end - 0.5) << "the chain stopped before the end of the bag";
    for (const char* node : {"ik_node: inverse kinematics", "id_node: inverse dynamics",
                             "so_node: static optimization"}) {  // still running at the end
      EXPECT_FALSE(std::isnan(diagnosticAt(out, node, "rejected", epoch + 8.0))) << node;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
