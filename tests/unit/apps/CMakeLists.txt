tissueq_test(test_apps_kit SOURCES test_atomic_file.cpp test_plot.cpp DEPS tissueq::plot tissueq::appkit)
