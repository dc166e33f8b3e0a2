tissueq_test(test_vision_hsv_threshold SOURCES test_hsv_threshold.cpp
  DEPS tissueq::vision opencv_core opencv_imgproc)
tissueq_test(test_vision_assignment SOURCES test_ttp_assignment.cpp DEPS tissueq::vision)
tissueq_test(test_vision_tracker
  SOURCES test_ttp_tracker.cpp test_tracker_bad_input.cpp
  DEPS tissueq::vision)
tissueq_test(test_vision_allocations SOURCES test_tracker_allocations.cpp
  DEPS tissueq::vision tissueq_alloc_guard)
tissueq_test(test_vision_loop SOURCES test_vision_loop.cpp DEPS tissueq::vision Threads::Threads)
find_package(OpenCV REQUIRED COMPONENTS imgcodecs videoio)
tissueq_test(test_hal_video SOURCES test_video_backends.cpp test_paced_camera.cpp test_media.cpp
  DEPS tissueq::hal_video opencv_core opencv_imgcodecs opencv_videoio)
tissueq_test(test_track_command SOURCES test_track_command.cpp
  DEPS tissueq::vision opencv_imgcodecs)
target_compile_definitions(test_track_command PRIVATE TISSUEQ_BIN="$<TARGET_FILE:tissueq>"
  TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(test_track_command tissueq)
# On frames rendered by the simulated plant (OSMesa) against its true projections.
if(TARGET tissueq_system)
  tissueq_test(test_vision_rendered SOURCES test_rendered_frames.cpp
    DEPS tissueq::vision tissueq::system)
  target_compile_definitions(test_vision_rendered PRIVATE
    TISSUEQ_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
endif()
