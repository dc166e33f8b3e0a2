tissueq_test(test_sim_tissue
  SOURCES test_tissue.cpp test_tissue_physics.cpp
  DEPS tissueq::sim tissueq_alloc_guard)
tissueq_test(test_sim_render
  SOURCES test_render.cpp
  DEPS tissueq::system)
target_compile_definitions(test_sim_render PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_hal_sim
  SOURCES test_hal_sim.cpp test_sim_arm_rcm.cpp
  DEPS tissueq::hal_sim tissueq::system tissueq::control tissueq_alloc_guard)
target_compile_definitions(test_hal_sim PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_sim_render_roi
  SOURCES test_render_roi.cpp
  DEPS tissueq::system)
target_compile_definitions(test_sim_render_roi PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# The threaded plant of `tissueq run` (PlantThread, the arm over its port,
# ArmStateTap) and the one SimArm over both ports.
tissueq_test(test_plant_thread
  SOURCES test_plant_thread.cpp
  DEPS tissueq::hal_sim tissueq::system tissueq_alloc_guard)
target_compile_definitions(test_plant_thread PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# Region culling: the same bytes as a region pass that sends every primitive.
tissueq_test(test_sim_render_cull
  SOURCES test_render_cull.cpp
  DEPS tissueq::system)
target_compile_definitions(test_sim_render_cull PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# Tissue::step()'s planar path (z left out) against the general loops, bit
# for bit, on the C1-C4 tissues (docs/simulation.md, "Training speed").
tissueq_test(test_tissue_planar
  SOURCES test_tissue_planar.cpp
  DEPS tissueq::system)
target_compile_definitions(test_tissue_planar PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_sim_render_thread
  SOURCES test_render_thread.cpp
  DEPS tissueq::hal_sim tissueq::system)
target_compile_definitions(test_sim_render_thread PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# llvmpipe rasterising on the calling thread, as training runs it
# (sim::prefer_inline_rasteriser). Under ThreadSanitizer this also keeps
# llvmpipe's own threads out: they hand fences over in ways TSan cannot see
# (uninstrumented libOSMesa), which it reports as a race inside Mesa.
set_tests_properties(test_sim_render_thread PROPERTIES ENVIRONMENT LP_NUM_THREADS=0)
# The renderer's kernels (sim/src: row pack, cell culling) and Tissue::positions
# against their plain versions.
tissueq_test(test_sim_render_kernels
  SOURCES test_render_kernels.cpp
  DEPS tissueq::system)
target_include_directories(test_sim_render_kernels PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_compile_definitions(test_sim_render_kernels PRIVATE
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
