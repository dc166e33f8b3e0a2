#pragma once
// The bus witness of test_hil_run_faults: can-utils log lines (the run's
// --can-log, or candump -L) parsed into frames, the RPDO1 fields, and the
// evidence of a VM stall: how long every drive was silent before a stop.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tissueq/firmware_if/cia402.hpp"
#include "tissueq/firmware_if/codec.hpp"

namespace tissueq::hil {

struct LogFrame {
  std::uint64_t t_us = 0;
  std::uint32_t id = 0;
  bool error = false;
  std::vector<std::uint8_t> data;
};

// "(1436509052.249713) vcan0 18A#0F00A0860100" lines; others are skipped.
inline std::vector<LogFrame> parse_log_text(const std::string& text) {
  std::vector<LogFrame> v;
  std::istringstream in(text);
  static const std::regex re(R"(\((\d+)\.(\d{6})\) \S+ ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*))");
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, re)) continue;
    LogFrame f;
    f.t_us = std::stoull(m[1]) * 1000000ull + std::stoull(m[2]);
    f.id = static_cast<std::uint32_t>(std::stoul(m[3], nullptr, 16));
    if (m[3].length() == 8 && (f.id & 0x20000000u) != 0) {
      f.error = true;
      f.id &= 0x1FFFFFFFu;
    }
    const std::string d = m[4];
    for (std::size_t i = 0; i + 1 < d.size(); i += 2)
      f.data.push_back(static_cast<std::uint8_t>(std::stoul(d.substr(i, 2), nullptr, 16)));
    v.push_back(f);
  }
  return v;
}

inline std::vector<LogFrame> parse_log(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return parse_log_text(s.str());
}

inline bool is_rpdo1(const LogFrame& f) {
  return !f.error && f.id > 0x200 && f.id <= 0x27F && f.data.size() == 6;
}
inline std::uint16_t controlword(const LogFrame& f) {
  return static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
}
inline std::int32_t target(const LogFrame& f) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(f.data[2]) |
                                   (static_cast<std::uint32_t>(f.data[3]) << 8) |
                                   (static_cast<std::uint32_t>(f.data[4]) << 16) |
                                   (static_cast<std::uint32_t>(f.data[5]) << 24));
}
inline bool is_sync(const LogFrame& f) {
  return !f.error && f.id == 0x080 && f.data.empty();
}
// SYNCs strictly between two times: the controller's cycles (one SYNC each),
// i.e. the simulated time between two events, which a stall of the whole guest
// does not stretch.
inline int syncs_between(const std::vector<LogFrame>& bus, std::uint64_t from_us,
                         std::uint64_t to_us) {
  int n = 0;
  for (const LogFrame& f : bus) n += is_sync(f) && f.t_us > from_us && f.t_us < to_us ? 1 : 0;
  return n;
}
// A frame one of the drives 1..4 sent: EMCY (0x08n), TPDO1 (0x18n), SDO
// response (0x58n), heartbeat / boot-up (0x70n). The log has no tx/rx marker;
// the CANopen function code says who sent it.
inline bool from_drive(const LogFrame& f) {
  if (f.error) return false;
  const std::uint32_t node = f.id & 0x7Fu, fn = f.id & 0x780u;
  return node >= 1 && node <= 4 && (fn == 0x080 || fn == 0x180 || fn == 0x580 || fn == 0x700);
}

// The first quick stop (RPDO1 controlword 0x0002) on the bus; 0 if none.
inline std::uint64_t first_quick_stop(const std::vector<LogFrame>& bus) {
  for (const LogFrame& f : bus)
    if (is_rpdo1(f) && controlword(f) == firmware_if::controlword::kQuickStop) return f.t_us;
  return 0;
}

// When the last of the drives 1..4 first said operation enabled in a TPDO1
// (statusword & 0x6F == 0x27): start-up is done, the cycle starts. 0 if not all did.
inline std::uint64_t all_enabled(const std::vector<LogFrame>& bus) {
  std::uint64_t first[5] = {0, 0, 0, 0, 0};
  for (const LogFrame& f : bus) {
    if (f.error || f.id < 0x181 || f.id > 0x184 || f.data.size() != 6) continue;
    const std::uint16_t sw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    const std::uint32_t n = f.id - 0x180;
    if ((sw & 0x6F) == 0x27 && first[n] == 0) first[n] = f.t_us;
  }
  std::uint64_t last = 0;
  for (int n = 1; n <= 4; ++n) {
    if (first[n] == 0) return 0;
    last = std::max(last, first[n]);
  }
  return last;
}

// A stretch in which no drive sent anything while the controller kept its
// cycle: `ms` long, `syncs` SYNCs sent in it (each a cycle whose TPDO1s every
// drive missed). The emulator serves all four drives from one process, so a
// stall of it (its vCPU descheduled by the host) silences every drive at once;
// a fault injected on one drive silences that drive only.
struct Silence {
  double ms = 0;
  int syncs = 0;
};

// The silence that ends at `until_us` (the first quick stop): since the last
// frame of any drive before it. {0, 0} when no drive frame precedes it.
inline Silence silence_before(const std::vector<LogFrame>& bus, std::uint64_t until_us) {
  std::uint64_t last = 0;
  for (const LogFrame& f : bus)
    if (f.t_us < until_us && from_drive(f)) last = f.t_us;
  Silence s;
  if (last == 0) return s;
  s.ms = static_cast<double>(until_us - last) / 1000.0;
  for (const LogFrame& f : bus)
    if (is_sync(f) && f.t_us > last && f.t_us < until_us) ++s.syncs;
  return s;
}

// The longest silence (by SYNCs, then by time) from the first enable-operation
// RPDO1 (the run) up to `until_us`, the one ending at `until_us` included.
inline Silence longest_silence(const std::vector<LogFrame>& bus, std::uint64_t until_us) {
  Silence best, cur;
  std::uint64_t last = 0;
  bool running = false;
  for (const LogFrame& f : bus) {
    if (f.t_us >= until_us) break;
    if (!running) {
      running = is_rpdo1(f) && controlword(f) == firmware_if::controlword::kEnableOperation;
      if (!running) continue;
      last = f.t_us;
    }
    if (from_drive(f)) {
      last = f.t_us;
      cur = {};
    } else if (is_sync(f)) {
      ++cur.syncs;
    }
    cur.ms = static_cast<double>(f.t_us - last) / 1000.0;
    if (cur.syncs > best.syncs || (cur.syncs == best.syncs && cur.ms > best.ms)) best = cur;
  }
  if (running && last != 0) {
    const Silence end = silence_before(bus, until_us);
    if (end.syncs > best.syncs || (end.syncs == best.syncs && end.ms > best.ms)) best = end;
  }
  return best;
}

// The longest gap between consecutive SYNCs (one per controller cycle; the
// quick stop at `until_us` closes the last one) from the first enable-operation
// RPDO1 up to `until_us`, in ms: how long the controller ran no cycle. The
// executor never sleeps more than a period, so a gap far beyond it is the
// controller's thread (its vCPU, a page fault over 9p) not running. 0 if none.
inline double longest_sync_gap(const std::vector<LogFrame>& bus, std::uint64_t until_us) {
  double best = 0;
  std::uint64_t last = 0;
  bool running = false;
  for (const LogFrame& f : bus) {
    if (f.t_us >= until_us) break;
    if (!running) {
      running = is_rpdo1(f) && controlword(f) == firmware_if::controlword::kEnableOperation;
      continue;
    }
    if (!is_sync(f)) continue;
    if (last != 0) best = std::max(best, static_cast<double>(f.t_us - last) / 1000.0);
    last = f.t_us;
  }
  if (last != 0 && until_us > last)
    best = std::max(best, static_cast<double>(until_us - last) / 1000.0);
  return best;
}

}  // namespace tissueq::hil
