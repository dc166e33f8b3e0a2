#include "tissueq/firmware_if/bus_load.hpp"

#include <cmath>
#include <cstdio>

namespace tissueq::firmware_if {

BusLoad bus_load(int axes, double servo_hz, double bitrate) noexcept {
  BusLoad b;
  if (axes < 1 || axes > 127 || !(servo_hz > 0.0) || !(bitrate > 0.0)) {
    std::snprintf(b.message, sizeof b.message,
                  "bus load: invalid configuration (axes %d, servo rate %g Hz, bitrate %g bit/s)",
                  axes, servo_hz, bitrate);
    return b;
  }
  const auto n = static_cast<std::uint32_t>(axes);
  b.frames_per_cycle = 1 + 2 * n;  // SYNC + RPDO1 + TPDO1 per axis
  b.bits_per_cycle = worst_case_frame_bits(0) + 2 * n * worst_case_frame_bits(6);
  b.load = static_cast<double>(b.bits_per_cycle) * servo_hz / bitrate;
  b.fits = b.load <= kMaxBusLoad;
  std::snprintf(b.message, sizeof b.message,
                "bus load %.1f%% (%u frames, %u bits worst case per cycle, %d axes at %g Hz on "
                "%g bit/s) %s 70%%",
                100.0 * b.load, b.frames_per_cycle, b.bits_per_cycle, axes, servo_hz, bitrate,
                b.fits ? "is within" : "exceeds");
  return b;
}

std::uint32_t min_period_us(int axes, double bitrate, double other_load) noexcept {
  if (axes < 1 || axes > 127 || !(bitrate > 0.0) || !(other_load >= 0.0) ||
      !(other_load < kMaxBusLoad))
    return 0;
  const auto n = static_cast<std::uint32_t>(axes);
  const double bits = worst_case_frame_bits(0) + 2.0 * n * worst_case_frame_bits(6);
  // bits * 1e6 / (P * bitrate) + other_load <= kMaxBusLoad, P a whole number of us.
  double p = std::ceil(bits * 1.0e6 / (bitrate * (kMaxBusLoad - other_load)));
  if (bits * 1.0e6 / (p * bitrate) + other_load > kMaxBusLoad) p += 1.0;  // rounding
  return p > 4.0e9 ? 0u : static_cast<std::uint32_t>(p);
}

}  // namespace tissueq::firmware_if
