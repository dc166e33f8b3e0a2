#pragma once
// CAN bus-load budget for the CSP cycle.
//
// A classic CAN data frame with an 11-bit id and n data bytes is 47 + 8n bits
// before stuffing; with worst-case stuffing (one stuff bit per 4 bits over the
// 34 + 8n stuffed bits) and the 3-bit interframe space it takes at most
// 55 + 10n bits (the figure the issue fixes; Davis et al., "Controller Area
// Network (CAN) schedulability analysis", 2007, gives 55 + 10n to within a bit).
// Per servo cycle the bus carries one SYNC (0 bytes) and, per axis, one RPDO1
// and one TPDO1 (6 bytes each).
#include <cstdint>

namespace tissueq::firmware_if {

inline constexpr double kMaxBusLoad = 0.70;  // above this, configurations are refused

constexpr std::uint32_t worst_case_frame_bits(std::uint32_t data_bytes) noexcept {
  return 55u + 10u * data_bytes;
}

struct BusLoad {
  std::uint32_t frames_per_cycle = 0;
  std::uint32_t bits_per_cycle = 0;  // worst case
  double load = 0.0;                 // bits per second / bitrate (1.0 = saturated)
  bool fits = false;                 // load <= kMaxBusLoad
  char message[128] = {};            // "bus load 62.4% ... fits" / "... exceeds 70%"
};

// Worst-case load of `axes` CSP drives at `servo_hz` on a `bitrate` bus. Invalid
// inputs (0 axes, > 127 axes, non-positive rate or bitrate) give fits = false and
// a message saying which. Pure, noexcept, no allocation; real-time safe.
BusLoad bus_load(int axes, double servo_hz, double bitrate) noexcept;

// The shortest whole-microsecond servo period at which `axes` CSP drives fit
// under kMaxBusLoad on a `bitrate` bus that already carries `other_load` (a
// fraction of the bitrate: the master heartbeat's frames, say). 0 when no
// period fits (invalid inputs, or other_load alone at the limit). At 1 Mbit/s,
// nothing else: 4 axes 1393 us, 6 axes 2050 us, 8 axes 2708 us. Pure, noexcept.
std::uint32_t min_period_us(int axes, double bitrate, double other_load = 0.0) noexcept;

}  // namespace tissueq::firmware_if
