# Shared compile settings.
#
# tissueq_warnings(target): -Wall -Wextra -Wpedantic (and -Werror with TISSUEQ_WERROR).
# tissueq_realtime_core(target): the real-time core rules that the compiler can
#   enforce: no exceptions, no RTTI. Code in such a target cannot throw or catch;
#   anything that wraps a throwing library lives in a non-core target.
function(tissueq_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wold-style-cast)
  if(TISSUEQ_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(tissueq_realtime_core target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
endfunction()

# tissueq_library(name [CORE] SOURCES ... DEPS ...)
# Adds the library tissueq_<name> with the alias tissueq::<name>, its public
# headers under <folder>/include.
function(tissueq_library name)
  cmake_parse_arguments(ARG "CORE;INTERFACE" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_INTERFACE)
    add_library(tissueq_${name} INTERFACE)
    target_include_directories(tissueq_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(tissueq_${name} INTERFACE ${ARG_DEPS})
    target_compile_features(tissueq_${name} INTERFACE cxx_std_20)
  else()
    add_library(tissueq_${name} STATIC ${ARG_SOURCES})
    target_include_directories(tissueq_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(tissueq_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_features(tissueq_${name} PUBLIC cxx_std_20)
    tissueq_warnings(tissueq_${name})
    if(ARG_CORE)
      tissueq_realtime_core(tissueq_${name})
    endif()
  endif()
  add_library(tissueq::${name} ALIAS tissueq_${name})
  # Installed and exported as tissueq::<name> (find_package(tissueq)).
  set_target_properties(tissueq_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS tissueq_${name} EXPORT tissueqTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# tissueq_test(name LABEL label SOURCES ... DEPS ...)
function(tissueq_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  tissueq_warnings(${name})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT})
endfunction()
