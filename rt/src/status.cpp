#include "tissueq/rt/status.hpp"

namespace tissueq::rt {

const char* to_string(Reason r) noexcept {
  switch (r) {
    case Reason::kNone:
      return "none";
    case Reason::kInvalidArgument:
      return "invalid_argument";
    case Reason::kNotConfigured:
      return "not_configured";
    case Reason::kNotEnabled:
      return "not_enabled";
    case Reason::kWouldBlock:
      return "would_block";
    case Reason::kTimeout:
      return "timeout";
    case Reason::kOutOfRange:
      return "out_of_range";
    case Reason::kStale:
      return "stale";
    case Reason::kIoError:
      return "io_error";
    case Reason::kDeviceFault:
      return "device_fault";
    case Reason::kHeartbeatLost:
      return "heartbeat_lost";
    case Reason::kBusOff:
      return "bus_off";
    case Reason::kFollowingError:
      return "following_error";
    case Reason::kMissingFeedback:
      return "missing_feedback";
    case Reason::kProtocol:
      return "protocol";
    case Reason::kEndOfStream:
      return "end_of_stream";
    case Reason::kUnsupported:
      return "unsupported";
    case Reason::kFaultLatched:
      return "fault_latched";
    case Reason::kPermission:
      return "permission";
    case Reason::kJointLimit:
      return "joint_limit";
    case Reason::kCount:
      break;
  }
  return "unknown";
}

const char* to_string(StatusCode c) noexcept {
  switch (c) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kError:
      return "error";
    case StatusCode::kFailSafe:
      return "fail_safe";
  }
  return "unknown";
}

}  // namespace tissueq::rt
