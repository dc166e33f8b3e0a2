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
//     phase() is kRunning (ok) or kFailed (failure_text() says why); with jaw
//     axes kRunning comes after the jaws closed (kJawClose, jaw.hpp)
//   each cycle: feed frames; read_cycle(now, state, out); write_cycle(cmd, out)
//   begin_shutdown(now); then every period: feed frames, step(now, out) until
//     kOff (every drive acknowledged) or kFailed
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/axis_supervisor.hpp"
#include "tissueq/firmware_if/drive.hpp"  // Outbox
#include "tissueq/firmware_if/master.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"
#include "tissueq/firmware_if/pdo_reader.hpp"
#include "tissueq/hal/types.hpp"
#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/hal_can/jaw.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::hal_can {

namespace fi = tissueq::firmware_if;

// Identity read from 0x1000 and 0x1018:1..4 at start-up (2..4 are optional in
// CiA 301: has_* says whether the drive has them).
struct DriveIdentity {
  std::uint32_t device_type = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
  bool has_product_code = false;
  bool has_revision = false;
  bool has_serial = false;
};

// What start-up found out about a drive's optional objects and PDOs.
struct DriveInterop {
  bool consumer_heartbeat = false;    // 0x1016: the drive supervises the master
  bool interpolation_period = false;  // 0x60C2 (else SYNC only)
  std::int8_t period_exponent = 0;    //   0x60C2:2 in force
  bool modes_object = false;          // 0x6502
  std::uint32_t supported_modes = 0;
  bool sync_period = false;                           // 0x1006 present (written = period)
  std::uint8_t rpdo = 0, tpdo = 0;                    // the PDO numbers the cycle uses
  bool rpdo_remapped = false, tpdo_remapped = false;  // false: used as mapped
  std::uint32_t remap_refusal = 0;                    // abort of the first refused remap write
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
  std::uint32_t rx_queue_dropped = 0;   // frames the kernel dropped on the shell's full
                                        // receive queue (SO_RXQ_OVFL), counted by the shell
  std::uint32_t master_heartbeats = 0;  // own heartbeats queued (0x700 + master_node)
  // The most consecutive cycles any axis went without its TPDO1 (running or
  // stopping): what the missed-TPDO limit was measured against; above
  // max_missed_tpdo only in the cycle that stopped the run.
  std::uint32_t worst_missed_tpdo = 0;
};

class CanMaster {
 public:
  enum class Phase : std::uint8_t {
    kIdle,       // not started
    kWaitBoot,   // waiting for every node's boot-up or heartbeat
    kIdentity,   // NMT pre-operational, then the probe: 0x1000, 0x1018, optional objects
    kConfigure,  // SDO plan (CSP, PDO mapping, heartbeat, period, window, limits, read-back)
    kMapping,    // PDO set read back, the cycle's PDOs chosen, their type / enable set
    kEnable,     // NMT start sent; CiA 402 enable with target = actual
    kJawClose,   // jaw axes only: the jaws ramp to arm.jaw.closed (the rest hold)
    kRunning,    // every axis Operation enabled; cycle calls allowed
    kFailSafe,   // a fault was seen: quick stop commanded, holding
    kShutdown,   // quick stop -> disable voltage -> NMT pre-operational
    kOff,        // shutdown acknowledged by every drive
    kFailed,     // start-up or shutdown failed; failure_text() says why
  };
  static constexpr std::size_t kPlanCap = 48;

  // ok, or error(kInvalidArgument) (see validate()). Resets everything.
  rt::Status configure(const CanArmConfig& cfg) noexcept;
  const CanArmConfig& config() const noexcept { return cfg_; }
  // The drives in use (config().axis_count), and the kinematics between the
  // grasper positions and their joints.
  std::size_t n_axes() const noexcept { return static_cast<std::size_t>(cfg_.axis_count); }
  const kinematics::ArmKinematics& kinematics() const noexcept { return kin_; }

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

  // Evaluates the TPDOs of the last SYNC into `out` (positions: the joints
  // through the kinematics' forward; rcm: out.joints too). Real-time safe. When the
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
  // Frames of this cycle into `out`: the grasper positions through the
  // kinematics' inverse to joints (cartesian: x, y themselves), RPDO1 to every
  // drive (a jaw axis: its ramp's target, jaw()), then SYNC. ok: queued.
  // error(kNotEnabled): not running, nothing queued. error(kInvalidArgument /
  // kOutOfRange): a setpoint is not finite / outside its axis travel, nothing
  // queued. error(kJointLimit): the kinematics refused the pose (near the port,
  // beyond a joint limit; last_refusal() says which), nothing queued. fail_safe(reason): in
  // fail-safe; the quick-stop RPDOs + SYNC are queued.
  rt::Status write_cycle(const hal::ArmCommand& cmd, fi::Outbox& out) noexcept;
  // Quick stop to every axis (RPDO1 controlword 0x02, target = last actual) then
  // SYNC, and enters kFailSafe (reason kNone if no fault was seen). Always ok.
  // A closed (or closing) jaw is not stopped: it gets enable operation at its
  // jaw target, here, in every fail-safe step and in the shutdown, so that it
  // keeps its grip; begin_shutdown() opens it only after a clean run with
  // jaw.open_at_end (then it is shut down like the others).
  rt::Status quick_stop(fi::Outbox& out) noexcept;

  Phase phase() const noexcept { return phase_; }
  // The jaw of grasper g (phase kAbsent without one): its ramp's phase,
  // target, goal, the close reached and the SYNCs it took. Real-time safe.
  const JawRamp& jaw(int grasper) const noexcept { return jaw_[static_cast<std::size_t>(grasper)]; }
  // Its last position actual in the jaw axis' unit (0 without a jaw).
  double jaw_position(int grasper) const noexcept;
  // begin_shutdown() commanded the jaws open (a clean run, jaw.open_at_end).
  bool jaw_open_commanded() const noexcept { return jaw_open_commanded_; }
  // The refusal of the last write_cycle that returned error(kJointLimit).
  const kinematics::Refused& last_refusal() const noexcept { return refusal_; }
  const FaultRecord& fault() const noexcept { return fault_; }
  const BusCounters& counters() const noexcept { return counters_; }
  BusCounters& counters() noexcept { return counters_; }
  const DriveIdentity& identity(std::size_t axis) const noexcept { return ident_[axis]; }
  const DriveInterop& interop(std::size_t axis) const noexcept { return interop_[axis]; }
  // The cycle's PDO layouts of an axis (as read back from the drive).
  const fi::PdoLayout& command_layout(std::size_t axis) const noexcept { return rx_layout_[axis]; }
  const fi::PdoLayout& feedback_layout(std::size_t axis) const noexcept {
    return sup_[axis].feedback_layout();
  }
  // One status line about an axis after start-up (identity values, PDOs used,
  // optional objects absent and what that means), e.g. "node 1: vendor
  // 0x00000000 product - revision -; RPDO1 re-mapped, TPDO1 re-mapped; no
  // 0x1016: this drive does not supervise the master's heartbeat; no 0x60C2:
  // SYNC period only". Not real-time (snprintf); never allocates.
  void describe_interop(std::size_t axis, char* buf, std::size_t n) const noexcept;
  const fi::AxisSupervisor& supervisor(std::size_t axis) const noexcept { return sup_[axis]; }
  // One line naming the failed phase, the node, the object as index:sub, the
  // SDO abort code with its CiA 301 meaning, what to change (a config field or
  // a drive setting), then the drive's state and last EMCY; "" if none.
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
  void step_mapping(std::uint64_t now_us, fi::Outbox& out) noexcept;
  bool step_finish(std::uint64_t now_us, fi::Outbox& out) noexcept;  // true: all done
  void build_probe(std::size_t a) noexcept;
  bool take_probe(std::size_t a) noexcept;    // false: refused (fail() called)
  bool check_expect(std::size_t a) noexcept;  // false: refused (fail() called)
  void build_plan(std::size_t a) noexcept;
  // With an EDS (cfg_.axes[a].eds.facts.loaded), can_master_eds.cpp:
  // refuses before any frame what the file rules out (no CSP bit, a needed
  // object absent or not writable); false: refused (failure_ set).
  bool check_eds(std::size_t a) noexcept;
  // true without an EDS, else when the EDS declares (index, sub) writable
  // with that size (check_write) / readable.
  bool eds_writes(std::size_t a, std::uint16_t index, std::uint8_t sub,
                  std::uint8_t size) const noexcept;
  bool eds_reads(std::size_t a, std::uint16_t index, std::uint8_t sub) const noexcept;
  // The PDO1 re-mapping groups into p (none for a direction whose objects the
  // EDS declares const / read-only / absent); returns the step count and
  // sets remap_last_[a] (the enable step of each group, or kNoStep).
  std::size_t plan_remap(std::size_t a, fi::SdoStep* p) noexcept;
  // PdoReader mask of one direction when PDO1 was not re-mapped: the PDO
  // whose mapping the EDS declares with the cycle's objects, else all four.
  std::uint8_t read_back_mask(std::size_t a, bool rpdo) const noexcept;
  std::uint32_t probe_value(std::size_t a, std::uint8_t k) const noexcept;
  bool probe_done(std::size_t a, std::uint8_t k) const noexcept;
  bool choose_pdos(std::size_t a) noexcept;  // false: fail() called
  void build_finish(std::size_t a, const fi::PdoInfo& rx, const fi::PdoInfo& tx) noexcept;
  // One period of every axis' SDO sequencer (started with `plans`): sends what
  // each wants; the first failed transfer fails the start-up naming `phase`.
  enum class SdoRound : std::uint8_t { kRunning, kFailed, kDone };
  SdoRound step_sequencers(
      const char* phase, const std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes>& plans,
      std::uint64_t now_us, fi::Outbox& out) noexcept;
  void start_all(const std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes>& plans,
                 const std::array<std::size_t, hal::kMaxAxes>& lens) noexcept;
  // A failed SDO step: node, object, abort code and text, phase, what to change.
  void fail_sdo(const char* phase, std::size_t a, const fi::SdoStep& st,
                const fi::SdoSequencer& seq) noexcept;
  void fail_sdo_code(const char* phase, std::size_t a, const fi::SdoStep& st, std::uint32_t code,
                     bool mismatch, std::uint32_t got = 0) noexcept;
  void fail_object(const char* phase, std::size_t a, std::uint16_t index, std::uint8_t sub,
                   const char* what, const char* change) noexcept;
  void step_enable(std::uint64_t now_us, fi::Outbox& out) noexcept;
  // The jaws (can_master_jaw.cpp).
  int jaw_grasper(std::size_t axis) const noexcept;  // -1: not a jaw axis
  bool jaw_kept(std::size_t axis) const noexcept;    // closing/closed: never stopped
  void configure_jaws() noexcept;
  void begin_jaw_close(std::uint64_t now_us) noexcept;
  std::int32_t jaw_target(std::size_t axis, std::int32_t actual) noexcept;  // ramp step
  bool queue_jaw_cycle(fi::Outbox& out) noexcept;                           // true: no jaw moving
  int first_moving_jaw() const noexcept;
  void step_jaw_close(std::uint64_t now_us, fi::Outbox& out) noexcept;
  bool begin_jaw_open(std::uint64_t now_us) noexcept;
  bool step_jaw_open(std::uint64_t now_us, fi::Outbox& out) noexcept;  // true: open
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
  kinematics::ArmKinematics kin_{};
  kinematics::Refused refusal_{};
  std::array<fi::AxisSupervisor, hal::kMaxAxes> sup_{};
  std::array<fi::SdoClient, hal::kMaxAxes> sdo_;
  std::array<fi::SdoSequencer, hal::kMaxAxes> seq_;
  std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes> plan_{};
  std::array<std::size_t, hal::kMaxAxes> plan_len_{};
  static constexpr std::uint8_t kNoStep = 0xFF;
  // Plan position of each probe read (kNoStep: left out, the EDS lacks it).
  std::array<std::array<std::uint8_t, 10>, hal::kMaxAxes> probe_pos_{};
  std::array<std::array<std::uint8_t, 2>, hal::kMaxAxes> remap_last_{};  // RPDO1, TPDO1 groups
  std::array<std::uint8_t, hal::kMaxAxes> remap_steps_{};
  std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes> finish_{};
  std::array<std::size_t, hal::kMaxAxes> finish_len_{};
  std::array<fi::PdoReader, hal::kMaxAxes> pdo_reader_;
  bool finishing_ = false;  // kMapping: the finish plans run
  std::uint8_t period_value_ = 0;
  std::int8_t period_exponent_ = 0;
  std::array<std::uint8_t, hal::kMaxAxes> period_values_{};  // 0x60C2:1 per drive
  std::array<DriveIdentity, hal::kMaxAxes> ident_{};
  std::array<DriveInterop, hal::kMaxAxes> interop_{};
  std::array<fi::PdoLayout, hal::kMaxAxes> rx_layout_{};
  std::array<fi::EnableSequencer, hal::kMaxAxes> en_{};
  std::array<std::uint32_t, hal::kMaxAxes> reset_cycles_{};  // cycles since the fault reset
  std::array<bool, hal::kMaxAxes> reset_used_{};
  std::array<std::uint16_t, hal::kMaxAxes> last_cw_{};  // enable phase
  std::array<std::uint16_t, hal::kMaxAxes> last_emcy_{};
  std::array<std::int32_t, hal::kMaxAxes> hold_{};  // target while stopping
  std::array<JawRamp, rt::kGraspers> jaw_{};
  std::array<std::int32_t, rt::kGraspers> jaw_step_{};  // counts per SYNC (>= 1)
  std::array<std::int32_t, rt::kGraspers> jaw_tol_{};   // reached within, counts
  bool jaw_opening_ = false;                            // shutdown: the open runs first
  bool jaw_open_commanded_ = false;
  std::uint64_t jaw_deadline_us_ = 0;  // the close / the open must be done by then
  // SDO answers of this step, per axis (one per transfer at a time).
  std::array<fi::CanFrame, hal::kMaxAxes> sdo_rx_{};
  std::array<bool, hal::kMaxAxes> sdo_rx_valid_{};
  bool bus_fault_ = false;
  std::uint8_t shutdown_stage_ = 0;
  bool preop_sent_ = false;
  std::array<bool, hal::kMaxAxes> consumer_off_sent_{};
  std::uint64_t next_master_hb_us_ = 0;  // 0: the next call sends one
  FaultRecord fault_{};
  BusCounters counters_{};
  rt::Reason failure_reason_ = rt::Reason::kNone;
  char failure_[512] = {};
};

const char* to_string(CanMaster::Phase p) noexcept;

}  // namespace tissueq::hal_can
