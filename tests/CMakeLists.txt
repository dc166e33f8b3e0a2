# Test suite. Labels: unit, integration, hil, fuzz, slurm. `make test` runs them
# all (unit and integration twice: in the main build and under ASan+UBSan, `make asan`).
add_library(tissueq_alloc_guard STATIC support/alloc_guard.cpp)
target_include_directories(tissueq_alloc_guard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
tissueq_warnings(tissueq_alloc_guard)

# Every folder below adds its own tests; folders appear as the modules land.
foreach(dir unit integration hil fuzz bench layering slurm sanitizers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
