# tissueq::vision — the OpenCV TTP tracker and the vision loop (camera -> tracker
# -> mailbox). Not core: OpenCV throws, so it lives outside the -fno-exceptions
# targets and turns cv::Exception into Status values at its edge (ttp_tracker.cpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
tissueq_library(vision
  SOURCES
    src/bare_pipeline.cpp
    src/hsv_threshold.cpp
    src/synthetic_frames.cpp
    src/ttp_assignment.cpp
    src/ttp_tracker.cpp
    src/vision_loop.cpp
  DEPS tissueq::hal tissueq::rt opencv_core opencv_imgproc Threads::Threads)
