tissueq_test(test_hal_status SOURCES test_status.cpp test_clock.cpp DEPS tissueq::hal)
