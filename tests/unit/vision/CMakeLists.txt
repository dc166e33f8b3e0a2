tissueq_test(test_vision_assignment SOURCES test_ttp_assignment.cpp DEPS tissueq::vision)
