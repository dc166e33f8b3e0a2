#include "interop_log.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>

namespace tissueq::hil::interop {

namespace {

constexpr std::uint16_t kEnableOperation = 0x000F;
constexpr std::uint16_t kQuickStop = 0x0002;

bool pdo_of_drive(const LogFrame& f, std::uint32_t first_fn) {
  if (f.error || f.data.size() != 6) return false;
  const std::uint32_t fn = f.id & 0x780u, node = f.id & 0x7Fu;
  if (node < 1 || node > 4) return false;
  for (std::uint32_t k = 0; k < 4; ++k)
    if (fn == first_fn + 0x100u * k) return true;
  return false;
}

std::uint16_t word_of(const LogFrame& f) {
  return static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
}

bool enable_operation(const LogFrame& f) {
  return is_command(f) && word_of(f) == kEnableOperation;
}

}  // namespace

bool is_command(const LogFrame& f) {
  return pdo_of_drive(f, 0x200u);
}
bool is_feedback(const LogFrame& f) {
  return pdo_of_drive(f, 0x180u);
}
int node_of(const LogFrame& f) {
  return static_cast<int>(f.id & 0x7Fu);
}
std::int32_t value_at(const LogFrame& f) {
  return target(f);
}

std::uint64_t first_stop(const std::vector<LogFrame>& bus) {
  for (const LogFrame& f : bus)
    if (is_command(f) && word_of(f) == kQuickStop) return f.t_us;
  return 0;
}

std::uint64_t all_drives_enabled(const std::vector<LogFrame>& bus) {
  std::array<std::uint64_t, 5> first{};
  for (const LogFrame& f : bus)
    if (is_feedback(f) && (word_of(f) & 0x6F) == 0x27 && first[node_of(f)] == 0)
      first[node_of(f)] = f.t_us;
  std::uint64_t last = 0;
  for (int n = 1; n <= 4; ++n) {
    if (first[n] == 0) return 0;
    last = std::max(last, first[n]);
  }
  return last;
}

Feedback missed_feedback(const std::vector<LogFrame>& bus, std::uint64_t until_us) {
  Feedback r;
  bool running = false, open = false;
  std::array<bool, 5> seen{};
  std::array<int, 5> row{};
  std::array<std::uint64_t, 5> row_from{};
  std::uint64_t cycle_sync = 0;
  auto close_cycle = [&](std::uint64_t next_sync) {
    ++r.cycles;
    for (int n = 1; n <= 4; ++n) {
      if (!seen[n] && row[n] == 0) row_from[n] = cycle_sync;
      row[n] = seen[n] ? 0 : row[n] + 1;
      r.missed += seen[n] ? 0 : 1;
      if (row[n] > r.worst_in_row) {
        r.worst_in_row = row[n];
        r.worst_node = n;
        r.worst_from_us = row_from[n];
        r.worst_to_us = next_sync;
      }
    }
  };
  for (const LogFrame& f : bus) {
    if (until_us != 0 && f.t_us >= until_us) break;
    running = running || enable_operation(f);
    if (!running) continue;
    if (is_sync(f)) {
      if (open) close_cycle(f.t_us);
      open = true;
      cycle_sync = f.t_us;
      seen = {};
    } else if (open && is_feedback(f)) {
      seen[node_of(f)] = true;
    }
  }
  return r;
}

Follow follow(const std::vector<LogFrame>& bus, std::uint64_t until_us, int hold_syncs) {
  Follow r;
  std::array<bool, 5> have{}, moved{};
  std::array<std::int32_t, 5> first{}, latest{};
  std::array<int, 5> held{};
  std::array<bool, 5> counted{};  // this target's hold already checked
  for (const LogFrame& f : bus) {
    if (until_us != 0 && f.t_us >= until_us) break;
    if (enable_operation(f)) {
      const int n = node_of(f);
      const std::int32_t t = value_at(f);
      if (!have[n]) first[n] = t;
      if (have[n] && t != latest[n]) {
        held[n] = 0;
        counted[n] = false;
        moved[n] = true;
      }
      have[n] = true;
      latest[n] = t;
      r.largest_move = std::max(r.largest_move, std::abs(t - first[n]));
    } else if (is_sync(f)) {
      for (int n = 1; n <= 4; ++n) held[n] += have[n] ? 1 : 0;
    } else if (is_feedback(f) && have[node_of(f)] && (word_of(f) & 0x6F) == 0x27) {
      const int n = node_of(f);
      const std::int32_t err = std::abs(value_at(f) - latest[n]);
      r.worst_lag = std::max(r.worst_lag, err);
      // The first feedback after the hold (a late PDO answers a later SYNC:
      // under TCG 10-40 % do; the position must be on target all the same).
      if (moved[n] && held[n] >= hold_syncs && !counted[n]) {
        counted[n] = true;
        ++r.holds;
        r.worst_error = std::max(r.worst_error, err);
      }
    }
  }
  return r;
}

bool RampWatch::feed(const LogFrame& f) {
  if (enable_operation(f)) {
    const int n = node_of(f);
    const std::int32_t t = value_at(f);
    if (!have_[n]) first_[n] = t;
    if (have_[n] && t != latest_[n]) since_change_ = 0;
    have_[n] = true;
    latest_[n] = t;
    ramp_ = ramp_ || std::abs(t - first_[n]) >= min_move_;
  } else if (is_sync(f)) {
    ++since_change_;
  }
  return done();
}

std::string frames_between(const std::vector<LogFrame>& bus, std::uint64_t from_us,
                           std::uint64_t to_us, int max_lines) {
  std::string text;
  int lines = 0, left_out = 0;
  std::uint64_t last = from_us;
  for (const LogFrame& f : bus) {
    if (f.t_us < from_us || f.t_us > to_us) continue;
    if (lines >= max_lines) {
      ++left_out;
      continue;
    }
    char line[96];
    int n = std::snprintf(line, sizeof line, "  %llu +%lld %03X%s [",
                          static_cast<unsigned long long>(f.t_us),
                          static_cast<long long>(f.t_us) - static_cast<long long>(last), f.id,
                          f.error ? " error" : "");
    for (std::uint8_t b : f.data)
      if (n < 88)
        n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%02X", b);
    text += line;
    text += "]\n";
    last = f.t_us;
    ++lines;
  }
  if (left_out > 0) text += "  ... " + std::to_string(left_out) + " more frames\n";
  return text;
}

}  // namespace tissueq::hil::interop
