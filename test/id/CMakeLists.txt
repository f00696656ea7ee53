# id gtests (included from src/id/CMakeLists.txt).
rtmsk_add_gtest(test_id_solver ALLOCATION_COUNTER
  SOURCES test_id_solver.cpp
  LIBS rtmsk_id)
# J^T F of body wrenches by the recursive pass against Simbody (static optimization's reserves).
rtmsk_add_gtest(test_id_wrench_jacobian ALLOCATION_COUNTER
  SOURCES test_wrench_jacobian.cpp
  LIBS rtmsk_id)
rtmsk_add_gtest(test_id_coordinate_forces
  SOURCES test_coordinate_forces.cpp
  LIBS rtmsk_id)
rtmsk_add_gtest(test_id_ground_reaction
  SOURCES test_ground_reaction.cpp
  LIBS rtmsk_id rtmsk_filter rtmsk_sync rtmsk_sim)
# The root translation from a pelvis accelerometer synthesized on OpenSim's walking motion.
rtmsk_add_gtest(test_id_root_accelerometer
  SOURCES test_root_accelerometer.cpp
  LIBS rtmsk_id rtmsk_filter rtmsk_sync)
rtmsk_add_gtest(test_id_insole_loads
  SOURCES test_insole_loads.cpp
  LIBS rtmsk_id)
