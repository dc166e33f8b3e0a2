tissueq_test(test_vision_assignment SOURCES test_ttp_assignment.cpp DEPS tissueq::vision)
tissueq_test(test_vision_tracker
  SOURCES test_ttp_tracker.cpp test_tracker_bad_input.cpp
  DEPS tissueq::vision)
tissueq_test(test_vision_allocations SOURCES test_tracker_allocations.cpp
  DEPS tissueq::vision tissueq_alloc_guard)
