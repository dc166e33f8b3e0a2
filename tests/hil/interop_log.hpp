#pragma once
// The can-log reading of the interop matrix (test_hil_interop): the cycle's
// PDOs by what they carry, not by number (a fixed-mapping drive commands in
// RPDO3 and answers in TPDO3), and the figures of a run: start-up time, TPDOs
// missed, cycles from a fault's evidence to the quick stop, whether the
// positions followed the targets.
#include <cstdint>
#include <string>
#include <vector>

#include "run_fault_log.hpp"

namespace tissueq::hil::interop {

// A command PDO of drive 1..4: RPDO1..4 (0x200/0x300/0x400/0x500 + node) of 6
// bytes (controlword + target position, the cycle's layout on every personality).
bool is_command(const LogFrame& f);
// A feedback PDO: TPDO1..4 (0x180..0x480 + node) of 6 bytes (statusword +
// position actual; the other mapped TPDOs of fixed-mapping are 2 or 3 bytes).
bool is_feedback(const LogFrame& f);
int node_of(const LogFrame& f);
std::int32_t value_at(const LogFrame& f);  // bytes 2..5: target / position actual

// The first quick stop (controlword 0x0002 in a command PDO); 0 if none.
std::uint64_t first_stop(const std::vector<LogFrame>& bus);
// When the last of drives 1..4 first said operation enabled in its feedback
// PDO; 0 if not all did.
std::uint64_t all_drives_enabled(const std::vector<LogFrame>& bus);
using tissueq::hil::syncs_between;  // run_fault_log.hpp

// The cycles from the first enable-operation command to `until_us`: every
// SYNC but the last, and for each the drives whose feedback did not come
// before the next SYNC.
struct Feedback {
  int cycles = 0;
  int missed = 0;                   // feedback PDOs missing, all drives
  int worst_in_row = 0;             // the most consecutive misses of one drive
  int worst_node = 0;               // that drive
  std::uint64_t worst_from_us = 0;  // the SYNC opening the row's first missed cycle
  std::uint64_t worst_to_us = 0;    // the SYNC closing its last
};
Feedback missed_feedback(const std::vector<LogFrame>& bus, std::uint64_t until_us);
// The can log's frames from `from_us` to `to_us`, one "t_us +dt id [data]"
// line each, at most `max_lines` (then how many were left out): the evidence
// printed when a check on the log fails.
std::string frames_between(const std::vector<LogFrame>& bus, std::uint64_t from_us,
                           std::uint64_t to_us, int max_lines);

// The ramp check: the largest move of a target from its first enable-operation
// value, and every "hold" (a drive's target unchanged for `hold_syncs` SYNCs
// after it moved) with the first feedback after those SYNCs (once per target).
struct Follow {
  std::int32_t largest_move = 0;  // counts, any drive
  int holds = 0;                  // holds checked (after a move)
  std::int32_t worst_error = 0;   // |position actual - target| at those holds
  std::int32_t worst_lag = 0;     // |actual - latest target| at any feedback while moving
};
Follow follow(const std::vector<LogFrame>& bus, std::uint64_t until_us, int hold_syncs);

// Live trigger of the ramp run, fed the candump recording as it grows: true
// once a target moved by `min_move` counts from its first enable-operation
// value and then no target changed for `hold_syncs` SYNCs.
class RampWatch {
 public:
  RampWatch(std::int32_t min_move, int hold_syncs) : min_move_(min_move), hold_(hold_syncs) {}
  bool feed(const LogFrame& f);
  bool done() const { return ramp_ && since_change_ >= hold_; }

 private:
  std::int32_t min_move_;
  int hold_;
  bool have_[5] = {};
  std::int32_t first_[5] = {}, latest_[5] = {};
  bool ramp_ = false;
  int since_change_ = 0;
};

}  // namespace tissueq::hil::interop
