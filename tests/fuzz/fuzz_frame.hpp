#pragma once
// Builds CanFrames from fuzzer bytes: 2 bytes id, 1 byte len (NOT clamped, so
// decoders see DLCs above 8), 1 byte flags, 8 data bytes.
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"

namespace tissueq::fuzz {

inline constexpr std::size_t kFrameBytes = 12;

inline firmware_if::CanFrame frame_from(const std::uint8_t* p) {
  firmware_if::CanFrame f;
  f.id = static_cast<std::uint32_t>(p[0] | (p[1] << 8)) & 0x7FF;
  f.len = p[2];
  f.flags = p[3] & 0x07;
  for (int i = 0; i < 8; ++i) f.data[i] = p[4 + i];
  return f;
}

inline bool same_payload(const firmware_if::CanFrame& a, const firmware_if::CanFrame& b) {
  if (a.id != b.id || a.len != b.len) return false;
  for (int i = 0; i < a.len && i < 8; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace tissueq::fuzz
