# End-to-end runs of the tissueq binary (label integration).
find_package(nlohmann_json REQUIRED)
tissueq_test(test_closed_loop_e2e LABEL integration TIMEOUT 600 SOURCES test_closed_loop_e2e.cpp
  DEPS nlohmann_json::nlohmann_json tissueq::learning_io)
target_compile_definitions(test_closed_loop_e2e PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_closed_loop_e2e tissueq)

# make install / find_package(tissueq) from another project.
add_test(NAME package_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package_find_package PROPERTIES LABELS integration TIMEOUT 300)

# The systemd unit as make install leaves it (deploy/tissueq.service).
add_test(NAME systemd_unit_verify
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-unit.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(systemd_unit_verify PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)

# `tissueq run --config configs/sim-c1.yaml`: the realtime executor on the
# simulated plant (a policy trained in the test, seed 2), SIGINT, a bad config.
tissueq_test(test_run_sim LABEL integration TIMEOUT 600 SOURCES test_run_sim.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_run_sim PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_run_sim tissueq)

# Region-of-interest rendering: the same train.csv, weights and test summary
# as whole frames (c1 and c4, short budget).
tissueq_test(test_roi_identity LABEL integration TIMEOUT 600 SOURCES test_roi_identity.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_roi_identity PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_roi_identity tissueq)

# `tissueq can scan` where no bus is needed: exit codes and one-line errors.
tissueq_test(test_can_scan_cli LABEL integration SOURCES test_can_scan_cli.cpp)
target_compile_definitions(test_can_scan_cli PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_can_scan_cli tissueq)

# examples/echo_arm: a program with its own hal::Arm, built from the installed
# package alone, runs a trained policy's closed loop (docs/backends.md).
add_test(NAME example_echo_arm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(example_echo_arm PROPERTIES LABELS integration TIMEOUT 600)

# `tissueq sweep`: strict options, failed-to-run runs, stale records, CSV
# quoting, children that die with the sweep (issue 15, item 3).
tissueq_test(test_sweep_cli LABEL integration TIMEOUT 600 SOURCES test_sweep_cli.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_sweep_cli PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_sweep_cli tissueq)
# `tissueq bench generalise` on three generated scenes with short budgets:
# the files and their counts, resume, failures to run counted apart (issue 18).
tissueq_test(test_bench_generalise LABEL integration TIMEOUT 600 SOURCES test_bench_generalise.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_bench_generalise PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>")
add_dependencies(test_bench_generalise tissueq)
# Issue 15 items 4-5 on the command line: strict option values, usage errors
# exit 2 with the program's name (both programs), /dev/zero inputs, videos.
find_package(OpenCV REQUIRED COMPONENTS core videoio)
tissueq_test(test_strict_cli LABEL integration SOURCES test_strict_cli.cpp
  DEPS opencv_core opencv_videoio)
target_include_directories(test_strict_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_strict_cli PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_DRIVE_EMU="$<TARGET_FILE:tissueq-drive-emu>" TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_strict_cli tissueq tissueq-drive-emu)

# Checkpoints and resume: stop after k episodes (and SIGTERM), resume, cmp with
# an uninterrupted run; refusals; no mixed folders (docs/robustness.md).
tissueq_test(test_resume_identity LABEL integration TIMEOUT 900 SOURCES test_resume_identity.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_resume_identity PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_resume_identity tissueq)

# Full disks (tmpfs in a mount namespace) and one file too big (RLIMIT_FSIZE):
# named failures, the policy kept, no folder of two runs (docs/robustness.md).
add_test(NAME full_disk_outputs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-full-disk.sh $<TARGET_FILE:tissueq> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(full_disk_outputs PROPERTIES LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)

# `tissueq run` in train mode: checkpoint per episode, SIGTERM, --resume.
tissueq_test(test_run_resume LABEL integration TIMEOUT 600 SOURCES test_run_resume.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_run_resume PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_run_resume tissueq)

# Joint-limit refusals through `tissueq run` (issue 16): a safe stop with one
# stderr line naming grasper and limit (exit 3), an unreachable workspace refused
# before the run (exit 1).
tissueq_test(test_run_refusal LABEL integration TIMEOUT 600 SOURCES test_run_refusal.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_run_refusal PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_run_refusal tissueq)

# `tissueq scenes generate`: usage errors exit 2, one seed the same bytes.
tissueq_test(test_scenes_cli LABEL integration SOURCES test_scenes_cli.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_scenes_cli PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>")
add_dependencies(test_scenes_cli tissueq)

# `tissueq bench settle` (the settle early-exit study, docs/simulation.md
# "Training speed") on C1 and C3 with a short budget: the figures it writes
# are whole and consistent.
tissueq_test(test_bench_settle LABEL integration SOURCES test_bench_settle.cpp
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_bench_settle PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_bench_settle tissueq)
