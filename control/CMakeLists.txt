# tissueq::control — the periodic real-time loop and what runs in it.
# Core (no exceptions, no RTTI): executors, histograms, mailbox, ring, cycle code.
tissueq_library(control CORE
  SOURCES
    src/action_mapper.cpp
    src/controller.cpp
    src/latency_histogram.cpp
    src/lockstep_executor.cpp
    src/observation.cpp
    src/realtime_executor.cpp
    src/safety.cpp
    src/setpoint_shaper.cpp
  DEPS tissueq::hal tissueq::learning Threads::Threads)

# tissueq::vision — the OpenCV TTP tracker and the vision loop (camera -> tracker
# -> mailbox). Not core: OpenCV throws, so it lives outside the -fno-exceptions
# target and turns cv::Exception into Status values at its edge (ttp_tracker.cpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
tissueq_library(vision
  SOURCES
    src/vision/bare_pipeline.cpp
    src/vision/synthetic_frames.cpp
    src/vision/ttp_assignment.cpp
    src/vision/ttp_tracker.cpp
    src/vision/vision_loop.cpp
  DEPS tissueq::control opencv_core opencv_imgproc Threads::Threads)
