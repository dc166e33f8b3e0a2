tissueq_test(test_apps_kit SOURCES test_atomic_file.cpp test_plot.cpp DEPS tissueq::plot tissueq::appkit)

# `tissueq run`: the configuration loader (every shipped config loads; the
# error lines). The cross-thread sim plant is tested in tests/unit/sim.
if(TARGET tissueq_run)
  tissueq_test(test_run_config SOURCES test_run_config.cpp DEPS tissueq::run)
  target_compile_definitions(test_run_config PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
