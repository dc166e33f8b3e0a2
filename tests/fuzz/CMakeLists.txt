# libFuzzer targets (clang 14, -fsanitize=fuzzer,address,undefined): every
# firmware_if decoder and the EDS/DCF reader; the scene loader, the
# run-configuration loader (tissueq::system, over yaml-cpp, which is not
# instrumented) and the policy reader (tissueq::learning_io). They build in
# the `asan` tree (preset `fuzz` is the same tree: TISSUEQ_FUZZ=ON,
# build-asan/), which `make asan` builds whole for the ASan+UBSan unit and
# integration run; in the normal build a ctest test with LABEL fuzz per group
# runs each target briefly from its seed corpus (run-fuzzers.sh).
set(TISSUEQ_EDS_FUZZERS fuzz_eds)
set(TISSUEQ_FUZZERS fuzz_codec fuzz_sdo fuzz_drive fuzz_master fuzz_pdo)
set(TISSUEQ_LOADER_FUZZERS fuzz_scene fuzz_run_config fuzz_policy)
if(TISSUEQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TISSUEQ_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  # No vptr check: it needs the typeinfo that the core's -fno-rtti targets
  # never emit (a non-core caller of QLearner would not link).
  set(san -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
          -fno-omit-frame-pointer)
  # The libraries under test are instrumented too, so coverage guides the fuzzer.
  foreach(lib tissueq_firmware_if tissueq_firmware_if_eds tissueq_system tissueq_learning_io)
    target_compile_options(${lib} PRIVATE ${san} -fsanitize=fuzzer-no-link)
  endforeach()
  foreach(t ${TISSUEQ_FUZZERS} ${TISSUEQ_EDS_FUZZERS} ${TISSUEQ_LOADER_FUZZERS})
    add_executable(${t} ${t}.cpp)
    target_compile_options(${t} PRIVATE ${san} -fsanitize=fuzzer)
    target_link_options(${t} PRIVATE ${san} -fsanitize=fuzzer)
    tissueq_warnings(${t})
  endforeach()
  foreach(t ${TISSUEQ_FUZZERS} ${TISSUEQ_EDS_FUZZERS})
    target_link_libraries(${t} PRIVATE tissueq::firmware_if)
  endforeach()
  target_link_libraries(fuzz_eds PRIVATE tissueq::firmware_if_eds)
  target_link_libraries(fuzz_scene PRIVATE tissueq::system)
  target_link_libraries(fuzz_run_config PRIVATE tissueq::system)
  target_link_libraries(fuzz_policy PRIVATE tissueq::learning_io)
else()
  # Both build in build-asan: one at a time (RESOURCE_LOCK), never two ninjas
  # in one tree.
  add_test(NAME fuzz_firmware_if
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzers.sh ${PROJECT_SOURCE_DIR} ${TISSUEQ_FUZZERS}
            ${TISSUEQ_EDS_FUZZERS})
  set_tests_properties(fuzz_firmware_if PROPERTIES LABELS fuzz TIMEOUT 2400
    RESOURCE_LOCK tissueq_build_asan)
  # The loaders: 60 s each (docs/robustness.md "Sanitizers and fuzzers").
  add_test(NAME fuzz_loaders
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzers.sh ${PROJECT_SOURCE_DIR} ${TISSUEQ_LOADER_FUZZERS})
  set_tests_properties(fuzz_loaders PROPERTIES LABELS fuzz TIMEOUT 2400
    RESOURCE_LOCK tissueq_build_asan ENVIRONMENT "TISSUEQ_FUZZ_SECONDS=60")
endif()
