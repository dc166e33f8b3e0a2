# tissueq::system — bring-up: the one YAML field reader and the loaders on it
# (scene files -> sim::Scene, run configurations), the method's tuned defaults
# (defaults.hpp, with their provenance), the scene-to-controller derivation,
# the lockstep session on the simulated plant. Not core: it allocates and
# throws at bring-up and turns every error into one line naming file, line and
# field; nothing here runs inside the cycle. What a user's own robot program
# links (docs/architecture.md).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)  # the sweep's run records

tissueq_library(system
  SOURCES
    src/config_error.cpp
    src/yaml_reader.cpp
    src/yaml_structure.cpp
    src/scene_loader.cpp
    src/scene_validate.cpp
    src/scene_tracker.cpp
    src/run_config.cpp
    src/run_config_names.cpp
    src/kinematics_reader.cpp
    src/scene_setup.cpp
    src/sim_session.cpp
    src/checkpoint.cpp
    src/system_build.cpp
    src/system.cpp
    src/csv.cpp
    src/sweep_plan.cpp
    src/sweep_record.cpp
    src/sweep_run.cpp
    src/sweep_tables.cpp
    src/sweep_slurm.cpp
    src/sweep_collect.cpp
    src/generalise_stats.cpp
    src/generalise_runs.cpp
    src/generalise_tables.cpp
    src/scene_draw.cpp
    src/scene_generator.cpp
    src/system_checkpoint.cpp
    src/sim_vision.cpp
    src/background.cpp
    src/thread_sampler.cpp
    src/latency_figures.cpp
  DEPS tissueq::control tissueq::vision tissueq::hal_sim tissueq::hal_can tissueq::hal_can_log tissueq::hal_video
       tissueq::firmware_if
       tissueq::sim tissueq::learning tissueq::learning_io
  PRIVATE_DEPS yaml-cpp tissueq::firmware_if_eds nlohmann_json::nlohmann_json)
