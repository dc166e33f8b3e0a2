tissueq_test(test_sim_tissue
  SOURCES test_tissue.cpp test_tissue_physics.cpp
  DEPS tissueq::sim tissueq_alloc_guard)
tissueq_test(test_sim_scene
  SOURCES test_scene_io.cpp
  DEPS tissueq::sim_io)
target_compile_definitions(test_sim_scene PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
