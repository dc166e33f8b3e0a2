tissueq_test(test_apps_kit SOURCES test_atomic_file.cpp test_plot.cpp DEPS tissueq::plot tissueq::appkit)

# `tissueq run`: the cross-thread sim plant (apps/tissueq/plant_link).
if(TARGET tissueq_run)
  tissueq_test(test_plant_link SOURCES test_plant_link.cpp DEPS tissueq::run tissueq::system tissueq_alloc_guard)
  target_compile_definitions(test_plant_link PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
