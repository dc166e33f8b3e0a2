# The EDS/DCF reader's target (tissueq::firmware_if_eds), beside the decoders'.
set(TISSUEQ_EDS_FUZZERS fuzz_eds)
# libFuzzer targets for every firmware_if decoder (clang 14,
# -fsanitize=fuzzer,address,undefined). They build in the `fuzz` preset
# (TISSUEQ_FUZZ=ON, build-fuzz/); in the normal build a ctest test with LABEL
# fuzz builds that preset and runs each target briefly (run-fuzzers.sh).
set(TISSUEQ_FUZZERS fuzz_codec fuzz_sdo fuzz_drive fuzz_master fuzz_pdo)
if(TISSUEQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TISSUEQ_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  set(san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # The library under test is instrumented too, so coverage guides the fuzzer.
  target_compile_options(tissueq_firmware_if PRIVATE ${san} -fsanitize=fuzzer-no-link)
  target_compile_options(tissueq_firmware_if_eds PRIVATE ${san} -fsanitize=fuzzer-no-link)
  foreach(t ${TISSUEQ_FUZZERS} ${TISSUEQ_EDS_FUZZERS})
    add_executable(${t} ${t}.cpp)
    target_compile_options(${t} PRIVATE ${san} -fsanitize=fuzzer)
    target_link_options(${t} PRIVATE ${san} -fsanitize=fuzzer)
    target_link_libraries(${t} PRIVATE tissueq::firmware_if)
    if(t STREQUAL "fuzz_eds")
      target_link_libraries(${t} PRIVATE tissueq::firmware_if_eds)
    endif()
    tissueq_warnings(${t})
  endforeach()
else()
  add_test(NAME fuzz_firmware_if
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzers.sh ${PROJECT_SOURCE_DIR} ${TISSUEQ_FUZZERS}
            ${TISSUEQ_EDS_FUZZERS})
  set_tests_properties(fuzz_firmware_if PROPERTIES LABELS fuzz TIMEOUT 1200)
endif()
