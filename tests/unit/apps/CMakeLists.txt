tissueq_test(test_apps_kit SOURCES test_atomic_file.cpp test_plot.cpp DEPS tissueq::plot tissueq::appkit)

# `tissueq run`: the configuration loader (every shipped config loads; the
# error lines) and the cross-thread sim plant (apps/tissueq/plant_link).
if(TARGET tissueq_run)
  tissueq_test(test_run_config SOURCES test_run_config.cpp DEPS tissueq::run)
  target_compile_definitions(test_run_config PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tissueq_test(test_can_scan_output SOURCES test_can_scan_output.cpp
    DEPS tissueq::run tissueq_alloc_guard)
  tissueq_test(test_plant_link SOURCES test_plant_link.cpp DEPS tissueq::run tissueq::sim_io tissueq_alloc_guard)
  target_compile_definitions(test_plant_link PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
