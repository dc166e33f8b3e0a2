tissueq_test(test_executors
  SOURCES test_lockstep_executor.cpp test_realtime_executor.cpp test_executor_allocations.cpp
  DEPS tissueq::control tissueq_alloc_guard Threads::Threads)
tissueq_test(test_motion_safety
  SOURCES test_action_mapper.cpp test_setpoint_shaper.cpp test_safety.cpp test_safety_joints.cpp
  DEPS tissueq::control tissueq_alloc_guard)
tissueq_test(test_controller
  SOURCES test_controller.cpp test_controller_rules.cpp
  DEPS tissueq::control tissueq_alloc_guard)
