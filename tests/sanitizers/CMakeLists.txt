# In the asan tree only (preset asan): the reason for lsan.supp, checked both
# ways. The smallest correct OSMesa program must still leak inside libOSMesa
# without the suppressions (when a Mesa update fixes it, this test fails: drop
# the suppression) and must run clean with them.
if(NOT CMAKE_CXX_FLAGS MATCHES "fsanitize=address")
  return()
endif()
find_library(TISSUEQ_OSMESA_LIB OSMesa REQUIRED)
add_executable(osmesa_leak osmesa_leak.c)
target_compile_options(osmesa_leak PRIVATE -fsanitize=address -fno-omit-frame-pointer)
target_link_options(osmesa_leak PRIVATE -fsanitize=address)
target_link_libraries(osmesa_leak PRIVATE ${TISSUEQ_OSMESA_LIB})
set(supp ${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp)
add_test(NAME osmesa_leak_still_needs_suppression COMMAND osmesa_leak)
set_tests_properties(osmesa_leak_still_needs_suppression PROPERTIES LABELS unit
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;LSAN_OPTIONS=fast_unwind_on_malloc=0"
  PASS_REGULAR_EXPRESSION "LeakSanitizer: detected memory leaks.*libOSMesa")
add_test(NAME osmesa_leak_suppressed COMMAND osmesa_leak)
set_tests_properties(osmesa_leak_suppressed PROPERTIES LABELS unit
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;LSAN_OPTIONS=suppressions=${supp}:print_suppressions=0"
  FAIL_REGULAR_EXPRESSION "Suppressions used|LeakSanitizer")
