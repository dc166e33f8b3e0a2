# `tissueq sweep --slurm` against a real single-node Slurm the test starts and
# tears down (slurm-local.sh; Debian's slurmctld, slurmd, munge; root).
# About 1.5-2 min, most of it waiting for a 1-minute time limit. Skipped (77)
# when Slurm is not installed. Label slurm only (not integration): `make asan`
# runs the unit and integration labels again in its own tree.
if(TARGET tissueq)
  add_test(NAME slurm_sweep
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test-slurm-sweep.sh $<TARGET_FILE:tissueq> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_sweep PROPERTIES LABELS slurm TIMEOUT 600
    SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm)
endif()
