# Command-line programs. apps/common is the non-real-time tool kit they share
# (atomic files, progress bar, JSON output); exceptions are allowed here and
# stop at each command's edge with one clear line.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(tissueq_appkit STATIC
  common/src/atomic_file.cpp
  common/src/output_dir.cpp
  common/src/progress.cpp)
add_library(tissueq::appkit ALIAS tissueq_appkit)
target_include_directories(tissueq_appkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(tissueq_appkit PUBLIC nlohmann_json::nlohmann_json)
tissueq_warnings(tissueq_appkit)

# PNGs are encoded with libpng (png.hpp: OpenCV's settings, OpenCV's bytes),
# videos and image files read through hal_video's media module (loaded on
# first use): neither the plots nor the programs link imgcodecs or videoio.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
add_library(tissueq_plot STATIC plot/src/plot.cpp plot/src/png.cpp)
add_library(tissueq::plot ALIAS tissueq_plot)
target_include_directories(tissueq_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/include)
target_include_directories(tissueq_plot SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tissueq_plot PUBLIC tissueq::appkit opencv_core opencv_imgproc PRIVATE PNG::PNG ZLIB::ZLIB)
tissueq_warnings(tissueq_plot)

# Strict option values and the usage-error exit, shared by both programs
# (tissueq/option_checks.hpp).
add_library(tissueq_cli_options STATIC tissueq/option_checks.cpp)
target_include_directories(tissueq_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tissueq)
target_link_libraries(tissueq_cli_options PUBLIC CLI11::CLI11)
tissueq_warnings(tissueq_cli_options)

# `tissueq can scan`'s table and JSON, in a library so that its unit test links it
# (tests/unit/apps/test_can_scan_output.cpp).
add_library(tissueq_can_scan_output STATIC tissueq/can_scan_output.cpp)
target_include_directories(tissueq_can_scan_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tissueq)
target_link_libraries(tissueq_can_scan_output PUBLIC tissueq::hal_can tissueq::firmware_if
  nlohmann_json::nlohmann_json)
tissueq_warnings(tissueq_can_scan_output)

# summary.json `jaws` (apps/tissueq/jaw_report), a library for its unit test
# (tests/unit/apps/test_jaw_report.cpp).
add_library(tissueq_jaw_report STATIC tissueq/jaw_report.cpp)
target_include_directories(tissueq_jaw_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tissueq)
target_link_libraries(tissueq_jaw_report PUBLIC tissueq::hal_can nlohmann_json::nlohmann_json)
tissueq_warnings(tissueq_jaw_report)

# rt-tests' cyclictest run and its histogram read (the benches' measuring
# stick), a library for its unit test (tests/unit/apps/test_cyclictest.cpp).
add_library(tissueq_cyclictest STATIC tissueq/cyclictest.cpp)
target_include_directories(tissueq_cyclictest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tissueq)
tissueq_warnings(tissueq_cyclictest)

add_executable(tissueq
  tissueq/main.cpp
  tissueq/cmd_bench.cpp
  tissueq/bench_loop.cpp
  tissueq/bench_loop_report.cpp
  tissueq/cmd_render.cpp
  tissueq/bench_sim.cpp
  tissueq/bench_settle.cpp
  tissueq/cmd_track.cpp
  tissueq/bench_vision.cpp
  tissueq/bench_learner.cpp
  tissueq/tuning_options.cpp
  tissueq/run_output.cpp
  tissueq/episode_frames.cpp
  tissueq/cmd_train.cpp
  tissueq/cmd_test.cpp
  tissueq/bench_can.cpp
  tissueq/bench_can_loaded.cpp
  tissueq/bench_can_rig.cpp
  tissueq/bench_can_socket_loaded.cpp
  tissueq/cmd_baseline.cpp
  tissueq/cmd_sweep.cpp
  tissueq/cmd_sweep_slurm.cpp
  tissueq/bench_generalise.cpp
  tissueq/cmd_scenes.cpp
  tissueq/cmd_run.cpp
  tissueq/run_report.cpp
  tissueq/cmd_can_scan.cpp)
target_link_libraries(tissueq PRIVATE tissueq::control tissueq::vision tissueq::hal_video
  tissueq::system tissueq::learning tissueq::appkit CLI11::CLI11 tissueq_cli_options Eigen3::Eigen
  tissueq::learning_io tissueq::hal_sim tissueq::plot tissueq::hal_can
  tissueq::hal_can_log tissueq::firmware_if_socketcan tissueq_can_scan_output tissueq_jaw_report tissueq_cyclictest
  opencv_core opencv_imgproc)
# git_revision in summaries: regenerated at every build (not only at configure).
set(TISSUEQ_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/tissueq_git_revision.hpp)
add_custom_target(tissueq_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${TISSUEQ_REVISION_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${TISSUEQ_REVISION_HEADER}
  COMMENT "git revision for summaries")
add_dependencies(tissueq tissueq_git_revision)
target_include_directories(tissueq PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
tissueq_warnings(tissueq)
install(TARGETS tissueq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The drive emulator: CiA 402 drives on SocketCAN (firmware_if drive side).
add_library(tissueq_drive_emu_options STATIC drive_emu/options.cpp)
target_include_directories(tissueq_drive_emu_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/drive_emu)
target_link_libraries(tissueq_drive_emu_options PUBLIC tissueq::firmware_if CLI11::CLI11
  tissueq_cli_options)
tissueq_warnings(tissueq_drive_emu_options)
add_executable(tissueq-drive-emu drive_emu/main.cpp)
target_link_libraries(tissueq-drive-emu PRIVATE tissueq_drive_emu_options
                                                tissueq::firmware_if_socketcan CLI11::CLI11)
tissueq_warnings(tissueq-drive-emu)
install(TARGETS tissueq-drive-emu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Deployment files (docs/deployment.md): the systemd unit into
# <prefix>/lib/systemd/system (a path systemd reads for /usr/local; other
# prefixes: `systemctl link`), its ExecStart rewritten at install time to this
# prefix's bin/tissueq; the deployment page next to it for Documentation=.
install(CODE "
  file(READ \"${PROJECT_SOURCE_DIR}/deploy/tissueq.service\" unit)
  string(REPLACE \"/usr/local/bin/tissueq\" \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/tissueq\" unit \"\${unit}\")
  string(REPLACE \"file:///usr/local/share/doc/tissueq\" \"file://\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}\" unit \"\${unit}\")
  set(dst \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/tissueq.service\")
  message(STATUS \"Installing: \${dst}\")
  file(WRITE \"\${dst}\" \"\${unit}\")
")
install(FILES ${PROJECT_SOURCE_DIR}/docs/deployment.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
