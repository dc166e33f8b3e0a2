#pragma once
// The pure CiA 402 master behind the CAN arm: every decision of hal_can::CanArm
// (start-up sequencing, setpoint mapping, fault detection, safe stop, shutdown)
// without a socket. Frames come in through on_frame(), go out through a
// firmware_if::Outbox, time comes in as `now_us` (a monotonic microsecond clock).
//
// Nothing here blocks, allocates or throws; every call is bounded. The start-up
// and shutdown steps are real-time safe too, though the arm only promises that
// for the cycle calls (read_cycle, write_cycle, quick_stop).
//
// Call pattern:
//   configure(cfg)                     once; error(kInvalidArgument) on a bad cfg
//   begin_startup(now); then every period: feed frames, step(now, out) until
//     phase() is kRunning (ok) or kFailed (failure_text() says why)
//   each cycle: feed frames; read_cycle(now, state, out); write_cycle(cmd, out)
//   begin_shutdown(now); then every period: feed frames, step(now, out) until
//     kOff (every drive acknowledged) or kFailed
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/axis_supervisor.hpp"
#include "tissueq/firmware_if/drive.hpp"  // Outbox
#include "tissueq/firmware_if/master.hpp"
#include "tissueq/hal/types.hpp"
#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::hal_can {

namespace fi = tissueq::firmware_if;

// Identity read from 0x1000 and 0x1018:1..3 at start-up.
struct DriveIdentity {
  std::uint32_t device_type = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
};

// The first fault seen (latched until a new start-up).
struct FaultRecord {
  rt::Reason reason = rt::Reason::kNone;
  std::uint8_t node = 0;  // 0: the bus (bus-off, error frame)
  std::uint64_t time_us = 0;
  fi::DriveState state = fi::DriveState::kUnknown;
  std::uint16_t emcy_code = 0;
  std::uint16_t statusword = 0;
};

// Counters for logs and tests.
struct BusCounters {
  std::uint32_t unknown_frames = 0;     // ids outside our nodes / not CANopen
  std::uint32_t malformed = 0;          // our ids with wrong lengths or bad contents
  std::uint32_t error_frames = 0;       // controller error frames
  std::uint32_t back_pressure = 0;      // sends refused (ENOBUFS), counted by the shell
  std::uint32_t master_heartbeats = 0;  // own heartbeats queued (0x700 + master_node)
};

class CanMaster {
 public:
  enum class Phase : std::uint8_t {
    kIdle,       // not started
    kWaitBoot,   // waiting for every node's boot-up or heartbeat
    kIdentity,   // reading 0x1000, 0x1018:1..3
    kConfigure,  // SDO plan (CSP, PDO mapping, heartbeat, period, window, limits, read-back)
    kEnable,     // NMT start sent; CiA 402 enable with target = actual
    kRunning,    // every axis Operation enabled; cycle calls allowed
    kFailSafe,   // a fault was seen: quick stop commanded, holding
    kShutdown,   // quick stop -> disable voltage -> NMT pre-operational
    kOff,        // shutdown acknowledged by every drive
    kFailed,     // start-up or shutdown failed; failure_text() says why
  };
  static constexpr std::size_t kPlanCap = fi::kCspSetupSteps + 9;

  // ok, or error(kInvalidArgument) (see validate()). Resets everything.
  rt::Status configure(const CanArmConfig& cfg) noexcept;
  const CanArmConfig& config() const noexcept { return cfg_; }

  void begin_startup(std::uint64_t now_us) noexcept;
  void begin_shutdown(std::uint64_t now_us) noexcept;
  // Start-up / shutdown / fail-safe hold: one period's work. Puts the frames to
  // send in `out` (RPDOs before SYNC; the master heartbeat when due, in every
  // phase from begin_startup() until kOff / kFailed). Returns the phase after
  // the step.
  Phase step(std::uint64_t now_us, fi::Outbox& out) noexcept;

  // Every received frame (any phase). Unknown ids and wrong lengths are counted
  // and otherwise ignored. Controller error frames: bus-off, error-passive and
  // missing ACK latch a bus fault (seen by the next read_cycle).
  void on_frame(const fi::CanFrame& f, std::uint64_t now_us) noexcept;

  // Evaluates the TPDOs of the last SYNC into `out`. Real-time safe. When the
  // master heartbeat is due (config().master_heartbeat_ms) it is put in `tx`
  // too, whatever the status: send `tx` every cycle.
  // ok: fresh, healthy feedback of every axis. error(kMissingFeedback): some TPDO
  // missed, within max_missed_tpdo (out keeps the last values, feedback_fresh
  // false). error(kNotEnabled): not running (start-up not done). fail_safe(reason):
  // a fault (kHeartbeatLost, kDeviceFault for EMCY / fault / leaving Operation
  // enabled, kMissingFeedback beyond the tolerance, kFollowingError, kBusOff):
  // fault() records it, the phase is kFailSafe and the quick stop to every axis
  // is in `tx` (send it now: the stop leaves in the cycle the fault was seen).
  rt::Status read_cycle(std::uint64_t now_us, hal::ArmState& out, fi::Outbox& tx) noexcept;
  // Frames of this cycle into `out`: RPDO1 to every drive, then SYNC. ok: queued.
  // error(kNotEnabled): not running, nothing queued. error(kInvalidArgument /
  // kOutOfRange): a setpoint is not finite / outside its axis travel, nothing
  // queued. fail_safe(reason): in fail-safe; the quick-stop RPDOs + SYNC are queued.
  rt::Status write_cycle(const hal::ArmCommand& cmd, fi::Outbox& out) noexcept;
  // Quick stop to every axis (RPDO1 controlword 0x02, target = last actual) then
  // SYNC, and enters kFailSafe (reason kNone if no fault was seen). Always ok.
  rt::Status quick_stop(fi::Outbox& out) noexcept;

  Phase phase() const noexcept { return phase_; }
  const FaultRecord& fault() const noexcept { return fault_; }
  const BusCounters& counters() const noexcept { return counters_; }
  BusCounters& counters() noexcept { return counters_; }
  const DriveIdentity& identity(std::size_t axis) const noexcept { return ident_[axis]; }
  const fi::AxisSupervisor& supervisor(std::size_t axis) const noexcept { return sup_[axis]; }
  // One line naming the failed phase, drive id, state and last EMCY; "" if none.
  const char* failure_text() const noexcept { return failure_; }
  // Why kFailed: kTimeout (boot-up, enable, shutdown acks), kProtocol (identity,
  // SDO plan or read-back), kDeviceFault (stays in fault), kNotConfigured.
  rt::Reason failure_reason() const noexcept { return failure_reason_; }
  // "fault heartbeat_lost node 3 state operation_enabled emcy 0x0000 at 12345 us".
  void describe_fault(char* buf, std::size_t n) const noexcept;

 private:
  void fail(const char* what, std::size_t axis, rt::Reason why) noexcept;
  void latch(rt::Reason r, std::size_t axis, std::uint64_t now_us) noexcept;
  void step_boot(std::uint64_t now_us, fi::Outbox& out) noexcept;
  void step_identity(std::uint64_t now_us, fi::Outbox& out) noexcept;
  void step_configure(std::uint64_t now_us, fi::Outbox& out) noexcept;
  void step_enable(std::uint64_t now_us, fi::Outbox& out) noexcept;
  void step_shutdown(std::uint64_t now_us, fi::Outbox& out) noexcept;
  bool step_consumer_off(std::uint64_t now_us, fi::Outbox& out) noexcept;  // true: all done
  void produce_heartbeat(std::uint64_t now_us, fi::Outbox& out) noexcept;
  rt::Status evaluate(std::uint64_t now_us, hal::ArmState& out, fi::Outbox& tx) noexcept;
  void queue_all(std::uint16_t controlword, fi::Outbox& out) noexcept;  // RPDO1 x4, SYNC
  void sync(fi::Outbox& out) noexcept;
  int axis_of(std::uint8_t node) const noexcept;

  CanArmConfig cfg_{};
  bool configured_ = false;
  Phase phase_ = Phase::kIdle;
  std::uint64_t deadline_us_ = 0;
  std::uint64_t phase_start_us_ = 0;
  bool reset_sent_ = false;
  std::array<fi::AxisSupervisor, hal::kAxes> sup_{};
  std::array<fi::SdoClient, hal::kAxes> sdo_;
  std::array<fi::SdoSequencer, hal::kAxes> seq_;
  std::array<std::array<fi::SdoStep, kPlanCap>, hal::kAxes> plan_{};
  std::array<std::size_t, hal::kAxes> plan_len_{};
  std::array<std::uint8_t, hal::kAxes> ident_step_{};
  std::array<DriveIdentity, hal::kAxes> ident_{};
  std::array<fi::EnableSequencer, hal::kAxes> en_{};
  std::array<std::uint32_t, hal::kAxes> reset_cycles_{};  // cycles since the fault reset
  std::array<bool, hal::kAxes> reset_used_{};
  std::array<std::uint16_t, hal::kAxes> last_cw_{};  // enable phase
  std::array<std::uint16_t, hal::kAxes> last_emcy_{};
  std::array<std::int32_t, hal::kAxes> hold_{};  // target while stopping
  // SDO answers of this step, per axis (one per transfer at a time).
  std::array<fi::CanFrame, hal::kAxes> sdo_rx_{};
  std::array<bool, hal::kAxes> sdo_rx_valid_{};
  bool bus_fault_ = false;
  std::uint8_t shutdown_stage_ = 0;
  bool preop_sent_ = false;
  std::array<bool, hal::kAxes> consumer_off_sent_{};
  std::uint64_t next_master_hb_us_ = 0;  // 0: the next call sends one
  FaultRecord fault_{};
  BusCounters counters_{};
  rt::Reason failure_reason_ = rt::Reason::kNone;
  char failure_[160] = {};
};

const char* to_string(CanMaster::Phase p) noexcept;

}  // namespace tissueq::hal_can
