#include "rtmsk/ros/realtime_priority.h"

#include <dirent.h>
#include <ros/console.h>
#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace rtmsk::ros_layer {

int applyRealtimePriority(ros::NodeHandle& pnh, const std::string& node) {
  int priority = 0;
  pnh.param("realtime_priority", priority, 0);
  if (priority == 0) return 0;
  if (priority < 0 || priority > 99)
    throw std::runtime_error("~realtime_priority must be 0 (off) or 1-99, not " +
                             std::to_string(priority));
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) {
    ROS_WARN("%s: ~realtime_priority %d: cannot list /proc/self/task; normal priority",
             node.c_str(), priority);
    return 0;
  }
  sched_param sp{};
  sp.sched_priority = priority;
  int moved = 0, refused = 0, error = 0;
  while (const dirent* e = readdir(tasks)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const pid_t tid = static_cast<pid_t>(std::atoi(e->d_name));
    if (sched_setscheduler(tid, SCHED_FIFO, &sp) == 0) {
      ++moved;
    } else {
      ++refused;
      error = errno;
    }
  }
  closedir(tasks);
  if (refused > 0) {
    ROS_WARN(
        "%s: ~realtime_priority %d refused for %d of %d threads (%s; needs CAP_SYS_NICE or "
        "an RLIMIT_RTPRIO)",
        node.c_str(), priority, refused, moved + refused, std::strerror(error));
  } else {
    ROS_INFO("%s: %d threads at SCHED_FIFO priority %d", node.c_str(), moved, priority);
  }
  return moved;
}

}  // namespace rtmsk::ros_layer
