// CiA 306 numbers: decimal, 0x hexadecimal, leading-0 octal, with an optional
// $NODEID term (CiA 306-1 section 4.5.1: "$NODEID+0x180" or "0x180+$NODEID").
#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>

#include "eds_raw.hpp"

namespace tissueq::firmware_if::eds {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

int digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return 99;
}

// One plain term: [-]digits in base 10, 0x16 or leading-0 octal. Values up to
// 2^64 - 1 (UNSIGNED64) are kept as their two's-complement int64.
bool parse_plain(std::string_view s, std::int64_t& out) {
  s = trim(s);
  bool negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s.empty()) return false;
  unsigned base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  } else if (s.size() > 1 && s[0] == '0') {
    base = 8;
    s.remove_prefix(1);
  }
  std::uint64_t v = 0;
  for (char c : s) {
    const int d = digit_value(c);
    if (d >= static_cast<int>(base)) return false;
    if (__builtin_mul_overflow(v, base, &v) || __builtin_add_overflow(v, d, &v)) return false;
  }
  if (negative && v > (std::uint64_t{1} << 63)) return false;
  out = negative ? static_cast<std::int64_t>(~v + 1) : static_cast<std::int64_t>(v);
  return true;
}

}  // namespace

bool parse_number(std::string_view text, std::uint8_t node_id, std::int64_t& out, bool& uses_node) {
  const std::string_view s = trim(text);
  if (s.empty()) return false;
  constexpr std::string_view kNode = "$NODEID";
  // Find "$NODEID" case-insensitively.
  std::size_t at = std::string_view::npos;
  for (std::size_t i = 0; i + kNode.size() <= s.size(); ++i) {
    if (iequal(s.substr(i, kNode.size()), kNode)) {
      at = i;
      break;
    }
  }
  if (at == std::string_view::npos) {
    std::int64_t v = 0;
    if (!parse_plain(s, v)) return false;
    out = v;
    uses_node = false;
    return true;
  }
  std::string_view before = trim(s.substr(0, at));
  std::string_view after = trim(s.substr(at + kNode.size()));
  std::int64_t offset = 0;
  if (!before.empty()) {  // "0x180+$NODEID"
    if (!after.empty() || before.back() != '+') return false;
    before.remove_suffix(1);
    if (!parse_plain(before, offset)) return false;
  } else if (!after.empty()) {  // "$NODEID+0x180"
    if (after.front() != '+') return false;
    after.remove_prefix(1);
    if (!parse_plain(after, offset)) return false;
  }
  out = offset + node_id;
  uses_node = true;
  return true;
}

}  // namespace tissueq::firmware_if::eds
