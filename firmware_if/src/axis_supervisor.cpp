#include "tissueq/firmware_if/axis_supervisor.hpp"

namespace tissueq::firmware_if {

const char* to_string(AxisHealth h) noexcept {
  switch (h) {
    case AxisHealth::kOk:
      return "ok";
    case AxisHealth::kMissingFeedback:
      return "missing_feedback";
    case AxisHealth::kHeartbeatLost:
      return "heartbeat_lost";
    case AxisHealth::kEmcy:
      return "emcy";
    case AxisHealth::kDriveFault:
      return "drive_fault";
  }
  return "unknown";
}

void AxisSupervisor::configure(std::uint8_t node, std::uint32_t heartbeat_timeout_us,
                               std::uint8_t max_missed) noexcept {
  *this = AxisSupervisor{};
  node_ = node;
  max_missed_ = max_missed;
  heartbeat_.configure(node, heartbeat_timeout_us);
  layout_ = default_tpdo1(node);
}

void AxisSupervisor::on_frame(const CanFrame& f, std::uint64_t now_us) noexcept {
  if (node_ != 0 && f.id == layout_.cob_id && f.flags == 0) {
    // The feedback PDO (whatever its number and COB-ID).
    CspFeedback fb;
    if (decode_csp_tpdo(layout_, f, fb) == Result::kOk) {
      fb.node = node_;
      feedback_ = fb;
      has_feedback_ = fresh_ = true;
    } else {
      ++malformed_;
    }
    return;
  }
  const FrameClass c = classify(f);
  if (c.node != node_ || node_ == 0) return;
  switch (c.kind) {
    case FrameKind::kHeartbeat:
      (void)heartbeat_.on_frame(f, now_us);
      break;
    case FrameKind::kEmcy: {
      Emcy e;
      // EMCY 0x0000 is "error reset": it does not clear a latch, clear() does.
      if (decode_emcy(f, e) == Result::kOk && e.code != emcy_code::kNoError) {
        emcy_latched_ = true;
        emcy_code_ = e.code;
      }
      break;
    }
    default:
      break;
  }
}

AxisHealth AxisSupervisor::end_cycle(std::uint64_t now_us) noexcept {
  missed_ = fresh_ ? 0 : missed_ + 1;
  fresh_ = false;
  if (emcy_latched_) return AxisHealth::kEmcy;
  const DriveState s = state();
  if (has_feedback_ && (s == DriveState::kFault || s == DriveState::kFaultReactionActive)) {
    return AxisHealth::kDriveFault;
  }
  if (heartbeat_.lost(now_us)) return AxisHealth::kHeartbeatLost;
  if (missed_ > max_missed_) return AxisHealth::kMissingFeedback;
  return AxisHealth::kOk;
}

void AxisSupervisor::clear() noexcept {
  emcy_latched_ = false;
  emcy_code_ = 0;
  missed_ = 0;
}

}  // namespace tissueq::firmware_if
