#pragma once
// A CANopen identity value (0x1018:1..3) as a config writes it: decimal or
// 0x hex, 32 bits unsigned (EDS files write them in hex).
#include <cstdint>
#include <exception>
#include <string>

namespace tissueq::system::detail {

// true and `out` set when `text` is such a number; false otherwise.
inline bool parse_u32_id(const std::string& text, std::uint32_t& out) {
  if (text.empty() || text[0] == '-' || text[0] == '+') return false;
  std::size_t used = 0;
  unsigned long long x = 0;
  try {
    x = std::stoull(text, &used, 0);
  } catch (const std::exception&) {
    return false;
  }
  if (used != text.size() || x > 0xFFFFFFFFull) return false;
  out = static_cast<std::uint32_t>(x);
  return true;
}

}  // namespace tissueq::system::detail
