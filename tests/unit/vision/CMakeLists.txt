tissueq_test(test_vision_assignment SOURCES test_ttp_assignment.cpp DEPS tissueq::vision)
tissueq_test(test_vision_tracker SOURCES test_ttp_tracker.cpp DEPS tissueq::vision)
