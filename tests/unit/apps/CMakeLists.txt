# test_plot reads the PNGs back with OpenCV directly (the plots encode them
# through the media module).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
tissueq_test(test_apps_kit SOURCES test_atomic_file.cpp test_plot.cpp test_png.cpp
  DEPS tissueq::plot tissueq::appkit opencv_imgcodecs)

# `tissueq can scan`'s output (apps/tissueq/can_scan_output).
tissueq_test(test_can_scan_output SOURCES test_can_scan_output.cpp
  DEPS tissueq_can_scan_output tissueq_alloc_guard)

# summary.json `jaws` (apps/tissueq/jaw_report) over in-process drives.
tissueq_test(test_jaw_report SOURCES test_jaw_report.cpp DEPS tissueq_jaw_report tissueq::firmware_if)

# cyclictest's histogram figures (apps/tissueq/cyclictest).
tissueq_test(test_cyclictest SOURCES test_cyclictest.cpp DEPS tissueq_cyclictest)
