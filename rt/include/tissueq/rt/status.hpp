#pragma once
// Errors as values for the real-time core.
//
// Every HAL call and every cycle step returns a Status. Its code says what the
// caller must do; its reason says why, for logs and tests. A Status is a
// trivially copyable 4-byte value: returning one never allocates.
#include <cstdint>

namespace tissueq::rt {

enum class StatusCode : std::uint8_t {
  kOk = 0,        // the call did what it says
  kError = 1,     // it did not; the system is still safe and the caller may retry or give up
  kFailSafe = 2,  // stop and hold now: the caller must command a safe stop (or is in one)
};

enum class Reason : std::uint16_t {
  kNone = 0,
  kInvalidArgument,  // an argument is out of its documented range
  kNotConfigured,    // configure() was not called or failed
  kNotEnabled,       // the device is not in its operational state
  kWouldBlock,       // nothing to read yet / back-pressure; retry next cycle
  kTimeout,          // a deadline passed
  kOutOfRange,       // a value left its limits (workspace, stretch, position window)
  kStale,            // the newest data is too old
  kIoError,          // an OS call failed
  kDeviceFault,      // the device reports a fault (drive fault state, EMCY)
  kHeartbeatLost,    // a CANopen heartbeat was missed
  kBusOff,           // the CAN controller went bus-off
  kFollowingError,   // a drive's following error exceeded its window
  kMissingFeedback,  // expected feedback (TPDO, frame) did not arrive
  kProtocol,         // a peer answered outside the protocol
  kEndOfStream,      // a video/image source has no more frames
  kUnsupported,      // the backend does not offer this
  kFaultLatched,     // a safety fault is latched; reset needed
  kPermission,       // the OS refused a right (SCHED_FIFO, mlockall, affinity, socket)
  kJointLimit,       // the kinematics refused a pose: a joint limit, the insertion range,
                // a joint speed or the singularity at the port (kinematics::Refusal says which)
  kCount
};

// Short stable names for logs ("heartbeat_lost"); never allocates.
const char* to_string(Reason r) noexcept;
const char* to_string(StatusCode c) noexcept;

struct [[nodiscard]] Status {
  StatusCode code = StatusCode::kOk;
  Reason reason = Reason::kNone;

  static constexpr Status ok() noexcept { return {}; }
  static constexpr Status error(Reason r) noexcept { return {StatusCode::kError, r}; }
  static constexpr Status fail_safe(Reason r) noexcept { return {StatusCode::kFailSafe, r}; }

  constexpr bool is_ok() const noexcept { return code == StatusCode::kOk; }
  constexpr bool is_fail_safe() const noexcept { return code == StatusCode::kFailSafe; }
  constexpr explicit operator bool() const noexcept { return is_ok(); }
  friend constexpr bool operator==(Status, Status) noexcept = default;
};

// The worse of two statuses (fail-safe > error > ok); the first reason wins a tie.
constexpr Status worst(Status a, Status b) noexcept {
  return static_cast<int>(b.code) > static_cast<int>(a.code) ? b : a;
}

}  // namespace tissueq::rt
