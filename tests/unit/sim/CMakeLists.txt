tissueq_test(test_sim_tissue
  SOURCES test_tissue.cpp test_tissue_physics.cpp
  DEPS tissueq::sim tissueq_alloc_guard)
tissueq_test(test_sim_scene
  SOURCES test_scene_io.cpp
  DEPS tissueq::sim_io)
target_compile_definitions(test_sim_scene PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_sim_render
  SOURCES test_render.cpp
  DEPS tissueq::sim_io)
target_compile_definitions(test_sim_render PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_hal_sim
  SOURCES test_hal_sim.cpp
  DEPS tissueq::hal_sim tissueq::sim_io tissueq::control tissueq_alloc_guard)
target_compile_definitions(test_hal_sim PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_sim_render_roi
  SOURCES test_render_roi.cpp
  DEPS tissueq::sim_io)
target_compile_definitions(test_sim_render_roi PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
