# tissueq::system: the loaders on the one YAML reader (scene files, run
# configurations: every shipped config loads; the error lines) and the
# scene-to-controller derivation.
tissueq_test(test_scene_loader SOURCES test_scene_loader.cpp DEPS tissueq::system)
target_compile_definitions(test_scene_loader PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_run_config SOURCES test_run_config.cpp test_run_config_eds.cpp test_run_config_rcm.cpp
  DEPS tissueq::system)
target_compile_definitions(test_run_config PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tissueq_test(test_scene_setup SOURCES test_scene_setup.cpp DEPS tissueq::system)
target_compile_definitions(test_scene_setup PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_system SOURCES test_system.cpp DEPS tissueq::system)
target_compile_definitions(test_system PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
