# ROS layer: one class per node (include/rtmsk/ros, src/ros) in library rtmsk_ros, executables in
# src/nodes whose main() constructs the node class and spins. Nothing numerical lives here.
set(ROS_DIR ${RTMSK_ROOT}/src/ros)
set(RTMSK_ROS_SOURCES ${ROS_DIR}/udp_socket.cpp ${ROS_DIR}/wait_for_subscribers.cpp
                       ${ROS_DIR}/sim_epoch.cpp ${ROS_DIR}/bag_recorder_node.cpp
                       ${ROS_DIR}/realtime_priority.cpp)
set(RTMSK_ROS_DEPS)
# bag_recorder: the chain's outputs into a bag without rosbag record's 100-message queues
set(RTMSK_NODES bag_recorder)

# rtmsk_node_group(REQUIRES <core libraries> SOURCES <src/ros files> NODES <executables>): a
# group of nodes builds once the core modules it needs exist (RTMSK_MODULES); its sources go into
# rtmsk_ros, which links the libraries.
macro(rtmsk_node_group)
  cmake_parse_arguments(_group "" "" "REQUIRES;SOURCES;NODES" ${ARGN})
  set(_group_ok ON)
  foreach(_lib ${_group_REQUIRES})
    if(NOT TARGET ${_lib})
      set(_group_ok OFF)
    endif()
  endforeach()
  if(_group_ok)
    foreach(_src ${_group_SOURCES})
      list(APPEND RTMSK_ROS_SOURCES ${ROS_DIR}/${_src})
    endforeach()
    list(APPEND RTMSK_ROS_DEPS ${_group_REQUIRES})
    list(APPEND RTMSK_NODES ${_group_NODES})
  endif()
endmacro()
rtmsk_node_group(REQUIRES rtmsk_sensors rtmsk_io
                 SOURCES ximu3_driver_node.cpp ximu3_sim_node.cpp insole_driver_node.cpp
                 NODES ximu3_driver ximu3_sim insole_driver)
rtmsk_node_group(REQUIRES rtmsk_sim SOURCES insole_sim_node.cpp NODES insole_sim)
# forceplate_sim: a trial's plates as WrenchStamped (the ExternalLoads splined as the tools do)
rtmsk_node_group(REQUIRES rtmsk_tools rtmsk_model SOURCES forceplate_sim_node.cpp
                 NODES forceplate_sim)
rtmsk_node_group(REQUIRES rtmsk_markers SOURCES apriltag_tracker_node.cpp NODES apriltag_tracker)
rtmsk_node_group(REQUIRES rtmsk_markers_scene SOURCES ar_video_sim_node.cpp NODES ar_video_sim)
# rtmsk_bag_to_sto: a replay's outputs as OpenSim .sto files (./rtmsk replay --sto)
rtmsk_node_group(REQUIRES rtmsk_ik rtmsk_ik_tools rtmsk_filter rtmsk_sync rtmsk_id
                 SOURCES ik_node.cpp bag_to_sto.cpp
                 NODES ik_node rtmsk_bag_to_sto)
rtmsk_node_group(REQUIRES rtmsk_id rtmsk_sync SOURCES id_node.cpp NODES id_node)
rtmsk_node_group(REQUIRES rtmsk_so rtmsk_muscle rtmsk_sync SOURCES so_node.cpp NODES so_node)
rtmsk_node_group(REQUIRES rtmsk_viz SOURCES model_visualizer_node.cpp NODES model_visualizer)
# The pipeline's simulator wrapper (scripts/pipeline_ximu3_sim) runs rtmsk_synth_imu at launch
# time: put it beside the nodes, where catkin_find/roslaunch look.
if(TARGET rtmsk_synth_imu)
  set_target_properties(rtmsk_synth_imu PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
list(REMOVE_DUPLICATES RTMSK_ROS_DEPS)

add_library(rtmsk_ros SHARED ${RTMSK_ROS_SOURCES})
target_include_directories(rtmsk_ros PRIVATE ${RTMSK_ROOT}/src)  # tools/load_signals.h
target_include_directories(rtmsk_ros PUBLIC ${RTMSK_INCLUDE} ${catkin_INCLUDE_DIRS}
                                            ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(rtmsk_ros PUBLIC ${RTMSK_ROS_DEPS} ${catkin_LIBRARIES} Threads::Threads)
add_dependencies(rtmsk_ros ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(rtmsk_ros PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(node ${RTMSK_NODES})
  add_executable(${node} ${RTMSK_ROOT}/src/nodes/${node}.cpp)
  target_link_libraries(${node} rtmsk_ros)
  set_target_properties(${node} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
set(RTMSK_NODES ${RTMSK_NODES} PARENT_SCOPE)

# The ROS tests (rostests, ROS gtests, the chain's scripts), each group guarded like its nodes.
include(${RTMSK_ROOT}/test/ros/CMakeLists.txt)
