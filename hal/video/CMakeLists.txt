# tissueq::hal_video — hal::Camera over OpenCV VideoCapture (V4L2 devices, video
# files) and over a folder of PNG images. Not core: OpenCV throws; every call
# turns exceptions into Status values.
#
# OpenCV's imgcodecs and videoio (and the ~215 shared objects they pull in) are
# not linked: they live in the module libtissueq_media.so, which media() loads
# on first use (include/tissueq/hal/video/media.hpp), so that a program that
# never touches an image file or a video never loads them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
include(GNUInstallDirs)
set(TISSUEQ_MEDIA_INSTALL_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/tissueq)
tissueq_library(hal_video
  SOURCES src/video_capture_camera.cpp src/image_sequence_camera.cpp src/open_video_source.cpp
    src/paced_camera.cpp src/media_loader.cpp
  DEPS tissueq::hal opencv_core
  PRIVATE_DEPS opencv_imgproc ${CMAKE_DL_LIBS})
target_compile_definitions(tissueq_hal_video PRIVATE
  TISSUEQ_MEDIA_INSTALL_DIR="${TISSUEQ_MEDIA_INSTALL_DIR}")

# The module: OpenCV only (none of our static libraries, so no -fPIC for them).
# Built into <build>/lib/tissueq/, where media() finds it from <build>/bin and
# <build>/tests; installed into <libdir>/tissueq/.
add_library(tissueq_media MODULE src/media_module.cpp)
target_include_directories(tissueq_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(tissueq_media SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tissueq_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
target_compile_features(tissueq_media PRIVATE cxx_std_20)
set_target_properties(tissueq_media PROPERTIES
  PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/tissueq
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
tissueq_warnings(tissueq_media)
# Whatever links hal_video runs with the module built beside it.
add_dependencies(tissueq_hal_video tissueq_media)
install(TARGETS tissueq_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tissueq)
