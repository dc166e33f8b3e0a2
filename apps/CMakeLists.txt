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

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(tissueq_plot STATIC plot/src/plot.cpp)
add_library(tissueq::plot ALIAS tissueq_plot)
target_include_directories(tissueq_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/include)
target_include_directories(tissueq_plot SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tissueq_plot PUBLIC tissueq::appkit ${OpenCV_LIBS})
tissueq_warnings(tissueq_plot)

add_executable(tissueq
  tissueq/main.cpp
  tissueq/cmd_bench.cpp
  tissueq/bench_loop.cpp
  tissueq/cyclictest.cpp
  tissueq/cmd_render.cpp
  tissueq/bench_sim.cpp
  tissueq/cmd_track.cpp
  tissueq/bench_vision.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
target_link_libraries(tissueq PRIVATE tissueq::control tissueq::appkit CLI11::CLI11 Eigen3::Eigen
  tissueq::sim_io opencv_core opencv_imgproc opencv_imgcodecs
  tissueq::vision tissueq::hal_video yaml-cpp)
tissueq_warnings(tissueq)
install(TARGETS tissueq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
