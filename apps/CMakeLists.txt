# Command-line programs. apps/common is the non-real-time tool kit they share
# (atomic files, progress bar, JSON output); exceptions are allowed here and
# stop at each command's edge with one clear line.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(tissueq_appkit STATIC
  common/src/atomic_file.cpp
  common/src/progress.cpp)
add_library(tissueq::appkit ALIAS tissueq_appkit)
target_include_directories(tissueq_appkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(tissueq_appkit PUBLIC nlohmann_json::nlohmann_json)
tissueq_warnings(tissueq_appkit)

add_executable(tissueq
  tissueq/main.cpp
  tissueq/cmd_bench.cpp
  tissueq/bench_loop.cpp
  tissueq/bench_learner.cpp
  tissueq/cyclictest.cpp)
target_link_libraries(tissueq PRIVATE tissueq::control tissueq::learning tissueq::appkit CLI11::CLI11 Eigen3::Eigen)
tissueq_warnings(tissueq)
install(TARGETS tissueq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
