# tissueq::rt — the bottom layer every other one may use (cactus-rt's
# CyclicThread and ArduPilot's AP_HAL/utility are the models): Status/Reason,
# the clocks (one MonotonicClock), CycleTask and SimulatedTime, LatestMailbox,
# LogRing, the latency histogram, the Observation message and the bounded
# read of small input files (configure time). Core (no
# exceptions, no RTTI), no dependency but the C++ library and POSIX clocks.
tissueq_library(rt CORE
  SOURCES
    src/status.cpp
    src/clock.cpp
    src/latency_histogram.cpp
    src/observation.cpp
    src/bounded_read.cpp
    src/cycle_trace.cpp)
