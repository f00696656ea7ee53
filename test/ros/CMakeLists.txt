# ROS tests (included from src/ros/CMakeLists.txt, after the nodes): the message gtest, the
# package checks, the rostests of the drivers and of the chain, the ROS gtests that run
# ./rtmsk record / replay / report, and the chain across two network namespaces. Each group is
# guarded like its nodes (RTMSK_NODES). ROS_HOME/ROS_LOG_DIR come from the caller's environment
# (./rtmsk sets ROS_HOME).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(_rt ${RTMSK_ROOT}/test/ros)
  rtmsk_add_gtest(test_messages SOURCES ${_rt}/test_messages.cpp LIBS ${catkin_LIBRARIES})
  add_dependencies(test_messages ${PROJECT_NAME}_generate_messages_cpp)
  # Every package.xml key resolves on Debian 12 and scripts/apt-packages.txt installs it.
  add_test(NAME rosdep_keys COMMAND ${_rt}/rosdep_keys.sh ${RTMSK_ROOT})
  set_tests_properties(rosdep_keys PROPERTIES TIMEOUT 300)
  # full_chain.launch's latency options (ik_filter, insole link, realtime_priority) as documented
  add_test(NAME launch_presets COMMAND ${_rt}/launch_presets.sh ${RTMSK_ROOT})
  set_tests_properties(launch_presets PROPERTIES TIMEOUT 120)
  catkin_add_gtest(test_timestamp_gap_counter ${_rt}/test_timestamp_gap_counter.cpp)
  if(TARGET test_timestamp_gap_counter)
    target_include_directories(test_timestamp_gap_counter PRIVATE ${RTMSK_INCLUDE})
  endif()

  # rtmsk_ros_gtest(<target> <source> [ROSTEST <.test>] [TIMEOUT <s>] [NODES <targets>]): a gtest
  # of test/ros linked to rtmsk_ros, put beside the nodes and built after the ones it starts.
  # ROSTEST: the test node of that rostest (add_rostest_gtest); else a plain gtest
  # (catkin_add_gtest) that runs the chain itself (./rtmsk record, replay, report).
  macro(rtmsk_ros_gtest target source)
    cmake_parse_arguments(_gt "" "ROSTEST;TIMEOUT" "NODES" ${ARGN})
    if(_gt_ROSTEST)
      add_rostest_gtest(${target} ${_rt}/${_gt_ROSTEST} ${_rt}/${source})
    else()
      catkin_add_gtest(${target} ${_rt}/${source} TIMEOUT ${_gt_TIMEOUT})
    endif()
    if(TARGET ${target})
      target_link_libraries(${target} rtmsk_ros)
      target_include_directories(${target} PRIVATE ${RTMSK_ROOT}/test)
      set_target_properties(${target} PROPERTIES
        RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
      if(_gt_NODES)
        add_dependencies(${target} ${_gt_NODES})
      endif()
    endif()
  endmacro()

  rtmsk_ros_gtest(test_bag_recorder test_bag_recorder.cpp ROSTEST bag_recorder.test)
  # ~realtime_priority of the processing nodes: every thread to SCHED_FIFO (no master needed)
  rtmsk_ros_gtest(test_realtime_priority test_realtime_priority.cpp TIMEOUT 30)
  if(ximu3_driver IN_LIST RTMSK_NODES AND ximu3_sim IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_ximu3_stream test_ximu3_stream.cpp ROSTEST ximu3_binary.test
                    NODES ximu3_driver ximu3_sim)
    add_rostest(${_rt}/ximu3_ascii.test DEPENDENCIES test_ximu3_stream ximu3_driver ximu3_sim)
    add_rostest(${_rt}/ximu3_loss.test DEPENDENCIES test_ximu3_stream ximu3_driver ximu3_sim)
  endif()
  if(insole_sim IN_LIST RTMSK_NODES AND insole_driver IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_insole_stream test_insole_stream.cpp ROSTEST insole_sim.test
                    NODES insole_driver insole_sim)
  endif()
  if(apriltag_tracker IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_apriltag_tracker test_apriltag_tracker.cpp ROSTEST apriltag_tracker.test
                    NODES apriltag_tracker)
    # the same with the tracker's ~tf_prefix: every frame name prefixed
    add_rostest(${_rt}/apriltag_tracker_prefixed.test DEPENDENCIES test_apriltag_tracker)
  endif()
  # The AR upper-body setup on its rendered video (full_chain.launch setup:=upper_body_ar).
  if(apriltag_tracker IN_LIST RTMSK_NODES AND ar_video_sim IN_LIST RTMSK_NODES AND
     ik_node IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_ar_upper_body test_ar_upper_body.cpp ROSTEST ar_upper_body.test
                    NODES apriltag_tracker ar_video_sim ik_node)
    # The same setup on a bag: ./rtmsk record (tag poses + images) and replay, vs the live chain.
    rtmsk_ros_gtest(test_ar_record_replay test_ar_record_replay.cpp TIMEOUT 300
                    NODES bag_recorder apriltag_tracker ar_video_sim ik_node rtmsk_bag_to_sto)
  endif()
  if(model_visualizer IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_model_visualizer test_model_visualizer.cpp ROSTEST model_visualizer.test
                    NODES model_visualizer)
  endif()
  # The processing chain (launch/pipeline.launch) and bad input to its nodes.
  if(ik_node IN_LIST RTMSK_NODES AND id_node IN_LIST RTMSK_NODES)
    rtmsk_ros_gtest(test_pipeline_bad_input test_pipeline_bad_input.cpp
                    ROSTEST pipeline_bad_input.test NODES ik_node id_node)
  endif()
  # The simulated chain: its processing nodes, both simulators (the IMUs' through
  # rtmsk_synth_imu) and both drivers.
  set(_chain OFF)
  if(ik_node IN_LIST RTMSK_NODES AND id_node IN_LIST RTMSK_NODES AND so_node IN_LIST RTMSK_NODES
     AND ximu3_sim IN_LIST RTMSK_NODES AND insole_sim IN_LIST RTMSK_NODES)
    set(_chain ON)
  endif()
  if(_chain AND TARGET rtmsk_synth_imu)
    set(_chain_nodes ik_node id_node so_node ximu3_sim ximu3_driver insole_sim insole_driver
                     rtmsk_synth_imu)
    rtmsk_ros_gtest(test_pipeline test_pipeline.cpp ROSTEST pipeline.test NODES ${_chain_nodes})
    # the same chain with clock-skewed IMUs, and with one IMU silent for a while
    add_rostest(${_rt}/pipeline_skewed.test DEPENDENCIES test_pipeline)
    add_rostest(${_rt}/pipeline_silent.test DEPENDENCIES test_pipeline)
    # the realistic simulated insoles (issue 13 item 6: simulated insoles, estimated shear)
    add_rostest(${_rt}/pipeline_realistic.test DEPENDENCIES test_pipeline)
    # launch/full_chain.launch: the full chain and the kinematics-only setup.
    rtmsk_ros_gtest(test_full_chain test_full_chain.cpp ROSTEST full_chain.test
                    NODES ${_chain_nodes})
    add_rostest(${_rt}/full_chain_lower_body.test DEPENDENCIES test_full_chain)
    add_rostest(${_rt}/full_chain_gait2392.test DEPENDENCIES test_full_chain)
    # so_node ~joint_reactions in the chain: /joint_reactions finite, stamped as /dynamics.
    rtmsk_ros_gtest(test_joint_reactions_topic test_joint_reactions_topic.cpp
                    ROSTEST joint_reactions.test NODES ${_chain_nodes})
    # Two subjects in two namespaces (~tf_prefix), id_node's JointState and ground reactions.
    rtmsk_ros_gtest(test_two_subjects test_two_subjects.cpp ROSTEST two_subjects.test
                    NODES ${_chain_nodes})
    # ./rtmsk report reduced (scripts/report: record + replay --sto + the table and plots).
    rtmsk_ros_gtest(test_report test_report.cpp TIMEOUT 900
                    NODES bag_recorder ${_chain_nodes} rtmsk_bag_to_sto)
    # ./rtmsk record + ./rtmsk replay --sto (scripts/record_sensors, scripts/replay_bag).
    rtmsk_ros_gtest(test_record_replay test_record_replay.cpp TIMEOUT 400
                    NODES bag_recorder ${_chain_nodes} rtmsk_bag_to_sto)
    # wrench_source:=forceplates recorded and replayed: the chain's ID against OpenSim's.
    if(forceplate_sim IN_LIST RTMSK_NODES)
      rtmsk_ros_gtest(test_forceplate_replay test_forceplate_replay.cpp TIMEOUT 300
                      NODES bag_recorder ik_node id_node so_node ximu3_sim ximu3_driver
                            forceplate_sim rtmsk_synth_imu rtmsk_bag_to_sto)
      # Another model by its subject profile alone (Gait10dof18musc): plates and insoles.
      rtmsk_ros_gtest(test_other_model_replay test_other_model_replay.cpp TIMEOUT 400
                      NODES bag_recorder ${_chain_nodes} forceplate_sim rtmsk_bag_to_sto
                            rtmsk_run_tool)
    endif()
    # setup:=lower_body on a bag: ./rtmsk record + replay --sto (IMUs only, kinematics only).
    rtmsk_ros_gtest(test_lower_body_replay test_lower_body_replay.cpp TIMEOUT 240
                    NODES bag_recorder ik_node ximu3_sim ximu3_driver rtmsk_synth_imu
                          rtmsk_bag_to_sto)
    # Faults: driver killed and respawned (live), insoles / one IMU silent and 20x (replays).
    rtmsk_ros_gtest(test_faults test_faults.cpp TIMEOUT 600 NODES bag_recorder ${_chain_nodes})
  endif()
  # The simulated chain across two network namespaces (two hosts) against one host.
  if(_chain)
    add_test(NAME multihost COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh ${_rt}/multihost.sh)
    set_tests_properties(multihost PROPERTIES TIMEOUT 420)
    # The install rules give an install space from which the chain runs.
    add_test(NAME install_space COMMAND ${_rt}/install_space.sh ${CMAKE_BINARY_DIR})
    set_tests_properties(install_space PROPERTIES TIMEOUT 240)
  endif()
endif()
