// Real-time scheduling of a node's threads (~realtime_priority), for a chain that must keep its
// latency on a machine that also runs other work (a shared 2-core host, a laptop with a desktop).
// Every thread of the process (the spinner, roscpp's transport and timer threads, the node's own
// workers) goes to SCHED_FIFO at the given priority once the node is set up, so a model load or a
// moment-arm fit at start-up runs at normal priority and cannot starve the machine. Threads made
// later inherit the policy (glibc's default PTHREAD_INHERIT_SCHED). The chain's threads block on
// their inputs, so they use a core only while a frame is in flight; the kernel's RT throttling
// (sched_rt_runtime_us, 95 % by default) still leaves the rest of the machine a share if one spins.
#pragma once

#include <ros/node_handle.h>

#include <string>

namespace rtmsk::ros_layer {

/// What setProcessThreadsFifo did: threads moved, threads the OS refused and the errno of the last
/// refusal (EPERM without CAP_SYS_NICE / RLIMIT_RTPRIO).
struct ThreadPolicyResult {
  int moved = 0, refused = 0, error = 0;
};

/// Every thread of this process (/proc/self/task) to SCHED_FIFO at `priority` (1-99), or back to
/// SCHED_OTHER with 0. Throws std::invalid_argument for a priority outside 0-99.
ThreadPolicyResult setProcessThreadsFifo(int priority);

/// Reads `~realtime_priority` (int, 1-99; unset or 0: normal scheduling, nothing changes) and
/// moves every thread of this process to SCHED_FIFO at that priority (setProcessThreadsFifo).
/// Returns the number of threads moved; the OS refusing (no CAP_SYS_NICE, RLIMIT_RTPRIO 0) is a
/// ROS_WARN naming `node`, not an error: the node runs at normal priority. Throws
/// std::runtime_error for a value outside 0-99.
int applyRealtimePriority(ros::NodeHandle& pnh, const std::string& node);

}  // namespace rtmsk::ros_layer
