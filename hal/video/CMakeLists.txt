# tissueq::hal_video — hal::Camera over OpenCV VideoCapture (V4L2 devices, video
# files) and over a folder of PNG images. Not core: OpenCV throws; every call
# turns exceptions into Status values.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
tissueq_library(hal_video
  SOURCES src/video_capture_camera.cpp src/image_sequence_camera.cpp src/open_video_source.cpp
    src/paced_camera.cpp
  DEPS tissueq::hal
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
