#include "rtmsk/ros/realtime_priority.h"

#include <dirent.h>
#include <ros/console.h>
#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace rtmsk::ros_layer {

ThreadPolicyResult setProcessThreadsFifo(int priority) {
  if (priority < 0 || priority > 99)
    throw std::invalid_argument("real-time priority must be 0 (normal scheduling) or 1-99, not " +
                                std::to_string(priority));
  ThreadPolicyResult r;
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) {
    r.refused = 1;
    r.error = errno;
    return r;
  }
  sched_param sp{};
  sp.sched_priority = priority;
  const int policy = priority > 0 ? SCHED_FIFO : SCHED_OTHER;
  while (const dirent* e = readdir(tasks)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const pid_t tid = static_cast<pid_t>(std::atoi(e->d_name));
    if (sched_setscheduler(tid, policy, &sp) == 0) {
      ++r.moved;
    } else if (errno != ESRCH) {  // (a thread that ended meanwhile is not a refusal)
      ++r.refused;
      r.error = errno;
    }
  }
  closedir(tasks);
  return r;
}

int applyRealtimePriority(ros::NodeHandle& pnh, const std::string& node) {
  int priority = 0;
  pnh.param("realtime_priority", priority, 0);
  if (priority == 0) return 0;
  if (priority < 0 || priority > 99)
    throw std::runtime_error("~realtime_priority must be 0 (off) or 1-99, not " +
                             std::to_string(priority));
  const ThreadPolicyResult r = setProcessThreadsFifo(priority);
  if (r.refused > 0) {
    ROS_WARN(
        "%s: ~realtime_priority %d refused for %d of %d threads (%s; needs CAP_SYS_NICE or an "
        "RLIMIT_RTPRIO): normal priority",
        node.c_str(), priority, r.refused, r.moved + r.refused, std::strerror(r.error));
  } else {
    ROS_INFO("%s: %d threads at SCHED_FIFO priority %d", node.c_str(), r.moved, priority);
  }
  return r.moved;
}

}  // namespace rtmsk::ros_layer
