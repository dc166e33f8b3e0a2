#include "tissueq/hal_can/jaw.hpp"

#include <cstdlib>

namespace tissueq::hal_can {

const char* to_string(JawPhase p) noexcept {
  switch (p) {
    case JawPhase::kAbsent:
      return "absent";
    case JawPhase::kIdle:
      return "idle";
    case JawPhase::kClosing:
      return "closing";
    case JawPhase::kClosed:
      return "closed";
    case JawPhase::kOpening:
      return "opening";
    case JawPhase::kOpen:
      return "open";
  }
  return "unknown";
}

void JawRamp::start(std::int32_t actual) noexcept {
  *this = JawRamp{};
  phase_ = JawPhase::kIdle;
  target_ = goal_ = actual;
}

void JawRamp::move_to(std::int32_t goal, bool closing) noexcept {
  goal_ = goal;
  cycles_ = 0;
  reached_ = 0;
  phase_ = closing ? JawPhase::kClosing : JawPhase::kOpening;
}

std::int32_t JawRamp::step(std::int32_t actual, std::int32_t max_step,
                           std::int32_t tolerance) noexcept {
  if (!moving()) return target_;
  ++cycles_;
  const std::int64_t left = static_cast<std::int64_t>(goal_) - target_;
  const std::int64_t s = max_step < 1 ? 1 : max_step;
  target_ = static_cast<std::int32_t>(target_ + (left > s ? s : (left < -s ? -s : left)));
  const std::int64_t off = static_cast<std::int64_t>(actual) - goal_;
  if (target_ == goal_ && std::llabs(off) <= tolerance) {
    reached_ = cycles_;
    if (phase_ == JawPhase::kClosing) {
      closed_reached_ = true;
      close_cycles_ = cycles_;
    }
    phase_ = phase_ == JawPhase::kClosing ? JawPhase::kClosed : JawPhase::kOpen;
  }
  return target_;
}

}  // namespace tissueq::hal_can
