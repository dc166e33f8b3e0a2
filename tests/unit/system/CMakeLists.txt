# tissueq::system: the loaders on the one YAML reader (scene files, run
# configurations: every shipped config loads; the error lines) and the
# scene-to-controller derivation.
tissueq_test(test_scene_loader SOURCES test_scene_loader.cpp DEPS tissueq::system)
target_compile_definitions(test_scene_loader PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_run_config SOURCES test_run_config.cpp test_run_config_eds.cpp test_run_config_rcm.cpp test_run_config_jaw.cpp
  DEPS tissueq::system)
target_compile_definitions(test_run_config PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tissueq_test(test_scene_setup SOURCES test_scene_setup.cpp DEPS tissueq::system)
target_compile_definitions(test_scene_setup PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
tissueq_test(test_system SOURCES test_system.cpp DEPS tissueq::system)
target_compile_definitions(test_system PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `tissueq sweep`'s library (system/sweep.hpp): seeds, plan, records, tables,
# the CSV writer; and its children (fake ones: a shell script as the binary).
tissueq_test(test_sweep SOURCES test_sweep.cpp DEPS tissueq::system)
tissueq_test(test_sweep_run SOURCES test_sweep_run.cpp DEPS tissueq::system)
tissueq_test(test_strict_inputs SOURCES test_strict_inputs.cpp DEPS tissueq::system)
target_compile_definitions(test_strict_inputs PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

tissueq_test(test_checkpoint SOURCES test_checkpoint.cpp DEPS tissueq::system tissueq_alloc_guard)
# `tissueq scenes generate`'s library: determinism, 50 scenes per family load
# and meet the constraints (rendered: ~30 s).
tissueq_test(test_scene_generator TIMEOUT 300 SOURCES test_scene_generator.cpp DEPS tissueq::system)
# `tissueq sweep --slurm`'s library with fake sbatch/squeue scripts (the real
# Slurm: tests/slurm/).
tissueq_test(test_sweep_slurm SOURCES test_sweep_slurm.cpp DEPS tissueq::system)

# `tissueq bench loop --background/--trace`'s library: the background of a sim
# run, the thread sampler, the rounds' latency figures; cycle_io and the traced
# executor under the allocation guard.
tissueq_test(test_background SOURCES test_background.cpp
  DEPS tissueq::system tissueq_alloc_guard Threads::Threads)
target_compile_definitions(test_background PRIVATE TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `tissueq bench generalise`'s library: Clopper-Pearson, obliquity, bins,
# causes of the runs that did not succeed (issue 18, item 2).
tissueq_test(test_generalise SOURCES test_generalise.cpp DEPS tissueq::system)
target_compile_definitions(test_generalise PRIVATE TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
