cmake_minimum_required(VERSION 3.25)
project(tissueq VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Each build tree keeps its own binaries (a second tree, e.g. a clang check,
# must not link over build/bin).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin CACHE PATH "where binaries land")
option(TISSUEQ_WERROR "Treat warnings as errors" OFF)
option(TISSUEQ_BUILD_TESTS "Build the test suite" ON)
option(TISSUEQ_FUZZ "Build libFuzzer targets (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TissueqOptions)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(TISSUEQ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# Dependencies point down only (docs/architecture.md; tests/layering/check-layers.sh
# fails the build's tests when an #include points up):
#   apps -> system -> control -> vision, learning, hal -> sim, firmware_if, kinematics -> rt
foreach(dir rt kinematics learning firmware_if sim hal vision control system apps)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(TISSUEQ_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# `cmake --install build --prefix P` (or `make install`): the libraries, their
# headers and a CMake package, so that another program can
# find_package(tissueq) and link tissueq::learning, tissueq::control, ...
include(CMakePackageConfigHelpers)
install(EXPORT tissueqTargets NAMESPACE tissueq:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tissueq)
configure_package_config_file(cmake/tissueqConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tissueqConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tissueq)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tissueqConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tissueqConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tissueqConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tissueq)
