#pragma once
// The master side of the contract: SDO client, start-up configuration plan,
// heartbeat consumer and CiA 402 enable sequencing, as step-able state machines.
//
// Pure: time comes in as `now_us` (any monotonic microsecond clock), frames come
// in through on_frame() and go out as return values; nothing blocks, allocates
// or throws. Every call is bounded and real-time safe. NMT, SYNC, RPDO encoding
// and TPDO/heartbeat/EMCY decoding are the codec functions in codec.hpp.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/cia402.hpp"
#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/frame.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

// One expedited SDO transfer at a time to one node (CiA 301 allows one per server).
class SdoClient {
 public:
  enum class State : std::uint8_t {
    kIdle,           // nothing started
    kBusy,           // request sent, waiting for the answer
    kDone,           // answered; value() holds an upload's data
    kAborted,        // the server aborted; abort_code() says why
    kTimedOut,       // no answer within the timeout (an abort 0x05040000 was produced)
    kProtocolError,  // the answer did not match the request (index, sub, command)
  };
  explicit SdoClient(std::uint32_t timeout_us = 100000) noexcept : timeout_us_(timeout_us) {}

  // Start a write of `size` (1..4) bytes / a read. kOk: `out` is the request to
  // send and the state is kBusy. kBadValue: busy or arguments out of range.
  Result write(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
               std::uint8_t size, std::uint64_t now_us, CanFrame& out) noexcept;
  Result read(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint64_t now_us,
              CanFrame& out) noexcept;
  // Feed every received frame; those that are not this transfer's answer are
  // ignored. Returns the state after the frame.
  State on_frame(const CanFrame& f) noexcept;
  // Checks the timeout. When it fires the state becomes kTimedOut, `abort_out`
  // holds the abort frame to send and `send_abort` is true.
  State on_tick(std::uint64_t now_us, CanFrame& abort_out, bool& send_abort) noexcept;

  State state() const noexcept { return state_; }
  std::uint32_t value() const noexcept { return value_; }
  std::uint8_t size() const noexcept { return size_; }
  std::uint32_t abort_code() const noexcept { return abort_; }
  void reset() noexcept { state_ = State::kIdle; }

 private:
  Result begin(const Sdo& m, std::uint8_t node, std::uint64_t now_us, CanFrame& out) noexcept;
  std::uint32_t timeout_us_;
  State state_ = State::kIdle;
  Sdo request_{};
  std::uint8_t node_ = 0;
  std::uint64_t deadline_us_ = 0;
  std::uint32_t value_ = 0;
  std::uint8_t size_ = 0;
  std::uint32_t abort_ = 0;
};

// How a step's abort is taken (SdoStep::flags). Without flags every abort fails
// the plan.
namespace step_flag {
inline constexpr std::uint8_t kOptional = 0x01;   // absent (0x06020000 / 0x06090011): skipped
inline constexpr std::uint8_t kRefusalOk = 0x02;  // read-only (0x06010002), unsupported access
                                                  // or value refused (0x0609003x): skipped
}  // namespace step_flag

// One step of a configuration plan: a write, or a read that must satisfy
// (value & expect_mask) == expect. A step skipped under its flags with
// group != 0 skips the plan's later steps of the same group too (a PDO's
// re-mapping stops at its first refused write).
struct SdoStep {
  bool write = true;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;
  std::uint32_t value = 0;
  std::uint32_t expect_mask = 0;
  std::uint32_t expect = 0;
  std::uint8_t flags = 0;
  std::uint8_t group = 0;
};

// What became of one step of a plan.
enum class StepOutcome : std::uint8_t {
  kPending,  // not reached (or the plan failed at it)
  kDone,     // written / read (value() holds a read's value)
  kAbsent,   // optional object not there: skipped
  kRefused,  // refused under kRefusalOk: skipped
  kSkipped,  // skipped with its group
};

struct CspSetup {
  std::uint16_t heartbeat_ms = 100;               // drive heartbeat producer 0x1017
  std::uint8_t master_node = 0;                   // != 0: drive consumes the master's heartbeat
  std::uint16_t master_heartbeat_timeout_ms = 0;  //   0x1016:1 timeout
  std::uint8_t period_value = 1;                  // 0x60C2:1 (period = value x 10^exponent s)
  std::int8_t period_exponent = -3;               // 0x60C2:2
  std::uint32_t following_error_window = 2000;    // 0x6065 counts
  std::int32_t limit_min = 0;                     // 0x607D (min = max = 0: no limits)
  std::int32_t limit_max = 0;
};

inline constexpr std::size_t kCspSetupSteps = 24;
// Fills `out` (capacity >= kCspSetupSteps) with the start-up plan for `node`:
// check 0x1000 is a 402 device, map RPDO1/TPDO1 per CiA 301 (disable, sub 0 = 0,
// entries, sub 0 = count, type 1, enable), heartbeat, CSP mode, period, window,
// limits. Returns the number of steps, 0 if `cap` is too small or node invalid.
std::size_t build_csp_setup(std::uint8_t node, const CspSetup& cfg, SdoStep* out,
                            std::size_t cap) noexcept;

// Runs a plan of SDO steps against one node, one transfer at a time.
class SdoSequencer {
 public:
  enum class State : std::uint8_t { kIdle, kRunning, kDone, kFailed };
  explicit SdoSequencer(std::uint32_t timeout_us = 100000) noexcept : client_(timeout_us) {}
  // `steps` must stay alive until done; n <= 64.
  void start(std::uint8_t node, const SdoStep* steps, std::size_t n) noexcept;
  // Call with each received frame (rx may be nullptr) and at least every few ms.
  // When `send` comes back true, `tx` is the next frame to put on the bus.
  State step(const CanFrame* rx, std::uint64_t now_us, CanFrame& tx, bool& send) noexcept;
  State state() const noexcept { return state_; }
  std::size_t failed_step() const noexcept { return index_; }  // when kFailed
  std::uint32_t abort_code() const noexcept { return client_.abort_code(); }
  SdoClient::State client_state() const noexcept { return client_.state(); }
  // Per step i < n of the plan: its outcome, the value a read returned, the
  // abort code of a skipped step.
  StepOutcome outcome(std::size_t i) const noexcept {
    return i < kMaxSteps ? outcome_[i] : StepOutcome::kPending;
  }
  std::uint32_t value(std::size_t i) const noexcept { return i < kMaxSteps ? value_[i] : 0; }
  static constexpr std::size_t kMaxSteps = 64;

 private:
  void skip(StepOutcome why) noexcept;
  SdoClient client_;
  std::array<StepOutcome, kMaxSteps> outcome_{};
  std::array<std::uint32_t, kMaxSteps> value_{};
  const SdoStep* steps_ = nullptr;
  std::size_t count_ = 0;
  std::size_t index_ = 0;
  std::uint8_t node_ = 0;
  State state_ = State::kIdle;
};

// Heartbeat consumer for one node (the master's 0x1016 entry).
class HeartbeatMonitor {
 public:
  void configure(std::uint8_t node, std::uint32_t timeout_us) noexcept;
  // Feed every frame; kOk when it was this node's heartbeat (state updated).
  Result on_frame(const CanFrame& f, std::uint64_t now_us) noexcept;
  // True once a heartbeat was seen and none arrived for longer than the timeout.
  bool lost(std::uint64_t now_us) const noexcept;
  bool seen() const noexcept { return seen_; }
  bool booted() const noexcept { return booted_; }  // a boot-up frame was seen
  NmtState state() const noexcept { return state_; }

 private:
  std::uint8_t node_ = 0;
  std::uint32_t timeout_us_ = 0;
  std::uint64_t last_us_ = 0;
  bool seen_ = false;
  bool booted_ = false;
  NmtState state_ = NmtState::kBootUp;
};

// CiA 402 enable sequencing: from each statusword received, the controlword to
// send next so the drive walks Fault -> SwitchOnDisabled -> ReadyToSwitchOn ->
// SwitchedOn -> OperationEnabled (or back down to SwitchOnDisabled when
// disabling). Fault reset is produced as a 0 -> 1 edge of bit 7.
class EnableSequencer {
 public:
  std::uint16_t next(std::uint16_t statusword, bool enable) noexcept;
  bool reached(std::uint16_t statusword, bool enable) const noexcept;

 private:
  std::uint16_t last_ = 0;
};

}  // namespace tissueq::firmware_if
