#pragma once
// The jaw axis of an RCM instrument (issue 16): what it is told to do and what
// it did. A jaw is a CSP drive like the others; the master moves its target
// on a ramp (at most `speed` per second, so each SYNC's step is bounded) to
// the closed position before the first episode, keeps it there through safe
// stops and the shutdown, and moves it to the open position only on the
// explicit end-of-run command (JawConfig::open_at_end, a clean end only).
//
// Pure, fixed-size, noexcept; JawRamp::step is real-time safe.
#include <cstdint>

namespace tissueq::hal_can {

// arm.jaw of the run configuration (docs/run.md): one setting for every jaw
// axis. Positions are in the jaw axis' unit (its AxisConfig: counts_per_m per
// unit, within [min_m, max_m]).
struct JawConfig {
  double closed = 0.0;                       // the grip position
  double open = 0.0;                         // where open_at_end moves it
  double speed = 0.5;                        // > 0: the ramp's speed, units per second
  double tolerance = 0.001;                  // > 0: |actual - goal| that counts as reached
  std::uint32_t close_timeout_us = 5000000;  // the close (and the open) must finish within this
  bool open_at_end = false;                  // open at a clean end of the run (never after a fault)
};

enum class JawPhase : std::uint8_t {
  kAbsent,   // no jaw axis on this instrument
  kIdle,     // not yet commanded (holds its enable position)
  kClosing,  // the ramp moves toward `closed`
  kClosed,   // closed reached; held (safe stops and shutdown included)
  kOpening,  // the end-of-run open is under way
  kOpen,     // open reached
};
const char* to_string(JawPhase p) noexcept;

// One jaw's ramp, in drive counts.
class JawRamp {
 public:
  // Starts holding `actual` (the enable position): target = goal = actual.
  void start(std::int32_t actual) noexcept;
  // Moves toward `goal` from the current target: kClosing or kOpening.
  void move_to(std::int32_t goal, bool closing) noexcept;
  // One SYNC: the target advances by at most `max_step` (>= 1) counts toward
  // the goal; once there and |actual - goal| <= tolerance the phase becomes
  // kClosed / kOpen (and reached_cycles() is the cycles it took). Returns
  // the target to send. Real-time safe.
  std::int32_t step(std::int32_t actual, std::int32_t max_step, std::int32_t tolerance) noexcept;
  JawPhase phase() const noexcept { return phase_; }
  std::int32_t target() const noexcept { return target_; }
  std::int32_t goal() const noexcept { return goal_; }
  // SYNC cycles from move_to() until reached (0 until then).
  std::uint32_t reached_cycles() const noexcept { return reached_; }
  // The close was reached (stays true after the open starts), in how many SYNCs.
  bool closed_reached() const noexcept { return closed_reached_; }
  std::uint32_t close_cycles() const noexcept { return close_cycles_; }
  bool moving() const noexcept {
    return phase_ == JawPhase::kClosing || phase_ == JawPhase::kOpening;
  }

 private:
  JawPhase phase_ = JawPhase::kAbsent;
  std::int32_t target_ = 0;
  std::int32_t goal_ = 0;
  std::uint32_t cycles_ = 0;
  std::uint32_t reached_ = 0;
  std::uint32_t close_cycles_ = 0;
  bool closed_reached_ = false;
};

}  // namespace tissueq::hal_can
