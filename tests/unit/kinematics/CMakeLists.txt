tissueq_test(test_kinematics
  SOURCES test_rcm.cpp test_arm_kinematics.cpp
  DEPS tissueq::kinematics tissueq_alloc_guard)
