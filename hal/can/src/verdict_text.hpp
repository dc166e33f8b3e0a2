#pragma once
// The scan verdict's text helpers (scan_verdict.cpp, scan_verdict_eds.cpp):
// printf into a NodeVerdict's fixed buffers, and one line for a read's fate.
// Internal to hal_can; noexcept, no allocation.
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "tissueq/firmware_if/sdo.hpp"
#include "tissueq/hal_can/scan_verdict.hpp"

namespace tissueq::hal_can::verdict {

// printf into a fixed buffer (truncating); the verdict texts are one line each.
__attribute__((format(printf, 3, 4))) inline void say(char* buf, std::size_t n, const char* fmt,
                                                      ...) noexcept {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, n, fmt, ap);
  va_end(ap);
}

// Appends one note, "; "-separated.
__attribute__((format(printf, 2, 3))) inline void note(NodeVerdict& v, const char* fmt,
                                                       ...) noexcept {
  const std::size_t used = std::strlen(v.notes);
  if (used + 3 >= sizeof v.notes) return;
  char* p = v.notes + used;
  std::size_t left = sizeof v.notes - used;
  if (used != 0) {
    std::memcpy(p, "; ", 3);
    p += 2;
    left -= 2;
  }
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(p, left, fmt, ap);
  va_end(ap);
}

inline bool ok(const ObjectRead* o) noexcept {
  return o != nullptr && o->status == ReadStatus::kOk;
}

// What went wrong with a read, for a message: "abort 0x06020000: object does not exist ...".
inline void describe(const ObjectRead* o, char* buf, std::size_t n) noexcept {
  if (o == nullptr || o->status == ReadStatus::kNotRead)
    say(buf, n, "not read: the node stopped answering");
  else if (o->status == ReadStatus::kAborted)
    say(buf, n, "abort 0x%08X: %s", o->abort_code, firmware_if::abort_text(o->abort_code));
  else if (o->status == ReadStatus::kTimedOut)
    say(buf, n, "no answer within the SDO timeout");
  else if (o->status == ReadStatus::kProtocolError)
    say(buf, n, "an SDO answer that fits no request");
  else
    say(buf, n, "read 0x%08X", o->value);
}

// A mapping (RPDO if rpdo, else TPDO; PDO k only when bit k-1 of `mask`) that
// carries both entries now; 0 if none.
int carried_by(const NodeReport& r, bool rpdo, std::uint32_t a, std::uint32_t b,
               std::uint8_t mask = 0x0F) noexcept;

// With an EDS (scan_verdict_eds.cpp): the refusals of the EDS-driven plan that
// depend on what the scan read (a re-mapping the file rules out and no PDO of
// the read-back set carrying the cycle); true when `v.reason` was set.
bool refuse_by_eds_pdos(const NodeReport& r, const AxisConfig& ax, NodeVerdict& v) noexcept;
// The notes of the EDS-driven plan: objects the node answers but the file
// lacks (unused) and the reverse, identity values that differ, PDOs used as
// declared.
void add_eds_notes(const NodeReport& r, const AxisConfig& ax, NodeVerdict& v) noexcept;

}  // namespace tissueq::hal_can::verdict
