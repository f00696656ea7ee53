// The one main() of the node executables (src/nodes): ros::init under the node's name, the node
// class constructed on the node handles (public, private "~"), its threads moved to real-time
// scheduling when ~realtime_priority is set (realtime_priority.h), then `spin` (ros::spin, a
// spinner, the simulators' run()); an exception on the way ends the process with ROS_FATAL
// "<name>: <what>" and exit code 1 (a bad param or file: roslaunch shows why the node died).
#pragma once

#include <ros/ros.h>

#include <exception>

#include "rtmsk/ros/realtime_priority.h"

namespace rtmsk::ros_layer {

/// `return runNode<MyNode>(argc, argv, "my_node", [](MyNode& node) { node.run(); });`
template <class Node, class Spin>
int runNode(int argc, char** argv, const char* name, Spin spin) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, pnh("~");
  try {
    Node node(nh, pnh);
    applyRealtimePriority(pnh, name);  // ~realtime_priority: after the set-up, before spinning
    spin(node);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace rtmsk::ros_layer
