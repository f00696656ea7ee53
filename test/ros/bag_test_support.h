// Reading recorded bags and running the record/replay scripts in the ROS tests
// (test_record_replay, test_faults, test_forceplate_replay, test_ar_record_replay,
// test_lower_body_replay, test_other_model_replay). Not real-time.
#pragma once

#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rtmsk::test {

/// Runs a shell command (a script of the chain) after printing it; its exit status.
inline int run(const std::string& cmd) {
  std::printf("+ %s\n", cmd.c_str());
  std::fflush(stdout);
  return std::system(cmd.c_str());
}

/// A new folder `<tmp>/<name>_<pid>` for a test's bags and logs.
inline std::filesystem::path freshTestDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// The environment prefix of a script run on a master of its own (roslaunch starts it), on port
/// base + pid mod 4000 (each test its own base, away from 11311 and the other tests), with
/// ROS_HOME `home` (the scripts' logs, the sim's truth file).
inline std::string ownMasterEnv(const std::string& home, int base) {
  return "ROS_MASTER_URI=http://localhost:" + std::to_string(base + getpid() % 4000) +
         " ROS_HOME=" + home + " ";
}

/// `./rtmsk record BAG SECONDS ARGS` (scripts/record_sensors) after `env`; its exit status.
inline int recordSensors(const std::string& env, const std::string& bag, double seconds,
                         const std::string& args) {
  return run(env + ros::package::getPath("rtmsk") + "/scripts/record_sensors " + bag + " " +
             std::to_string(seconds) + " " + args);
}

/// `./rtmsk replay BAG --out OUT ARGS` (scripts/replay_bag) after `env`; its exit status.
inline int replayBag(const std::string& env, const std::string& bag, const std::string& out,
                     const std::string& args) {
  return run(env + ros::package::getPath("rtmsk") + "/scripts/replay_bag " + bag + " --out " + out +
             " " + args);
}

/// The simulators' epoch as `./rtmsk record` printed it into `log` ("streaming from epoch E");
/// 0 if absent. (The bag's latched /rtmsk_sim/epoch can miss a short recording on a loaded
/// machine.)
inline double epochFromRecordLog(const std::string& log) {
  std::ifstream in(log);
  const std::string key = "streaming from epoch ";
  double epoch = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find(key) != std::string::npos)
      epoch = std::atof(line.c_str() + line.find(key) + key.size());
  return epoch;
}

/// Every message of `topic` in the bag at `path`, in the bag's order.
template <class M>
std::vector<M> readTopic(const std::string& path, const std::string& topic) {
  std::vector<M> v;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
  for (const rosbag::MessageInstance& m : view) v.push_back(*m.instantiate<M>());
  return v;
}

}  // namespace rtmsk::test
