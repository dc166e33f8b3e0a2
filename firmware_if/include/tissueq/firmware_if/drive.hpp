#pragma once
// The drive side of the contract: one CiA 402 servo axis as a CANopen slave.
//
// NMT slave (boot-up, pre-operational / operational / stopped, resets), SDO
// server over the object dictionary (CiA 301 PDO re-mapping rules enforced on
// writes), RPDO/TPDO per the mapping it was given, the CiA 402 power state
// machine, CSP with a motor model (position loop with speed and acceleration
// limits, software limits, following-error check -> EMCY 0x8611 and fault),
// heartbeat producer (0x1017) and consumer (0x1016), and injectable faults.
//
// The class is pure: time comes in as `now_us` (any monotonic microsecond
// clock), frames come in through on_frame() and go out through an Outbox. It
// never allocates, never blocks, and every call is bounded (real-time safe).
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/cia402.hpp"
#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/frame.hpp"
#include "tissueq/firmware_if/object_dictionary.hpp"
#include "tissueq/firmware_if/personality.hpp"

namespace tissueq::firmware_if {

// Frames a call wants sent, in order. Fixed capacity; overflow is counted.
class Outbox {
 public:
  static constexpr std::size_t kCapacity = 32;
  void push(const CanFrame& f) noexcept {
    if (size_ < kCapacity)
      frames_[size_++] = f;
    else
      ++dropped_;
  }
  std::size_t size() const noexcept { return size_; }
  const CanFrame& operator[](std::size_t i) const noexcept { return frames_[i]; }
  std::uint32_t dropped() const noexcept { return dropped_; }
  void clear() noexcept { size_ = 0; }

 private:
  std::array<CanFrame, kCapacity> frames_{};
  std::size_t size_ = 0;
  std::uint32_t dropped_ = 0;
};

struct DriveConfig {
  std::uint8_t node = 1;                         // 1..127
  std::int32_t initial_position = 0;             // counts
  std::uint16_t heartbeat_ms = 0;                // 0x1017 default (0 = off, CiA 301 default)
  std::uint32_t max_speed = 200000;              // 0x6080, counts/s
  std::uint32_t max_acceleration = 4000000;      // 0x60C5, counts/s^2
  std::uint32_t following_error_window = 2000;   // 0x6065, counts (0xFFFFFFFF = off)
  std::uint32_t vendor_id = 0x00000000;          // 0x1018:1 (no CiA vendor id: emulator)
  std::uint32_t product_code = 0x54510402;       // 0x1018:2 "TQ" 402
  std::uint32_t revision = 0x00010000;           // 0x1018:3
  Personality personality = Personality::kFull;  // personality.hpp
};

// Faults a test can switch on (set_faults) to see the master react.
struct FaultPlan {
  bool stop_heartbeat = false;         // heartbeat producer goes silent (boot-up still sent)
  std::uint16_t emcy_code = 0;         // != 0: after `emcy_after_syncs` SYNCs in operation
  std::uint32_t emcy_after_syncs = 0;  //   enabled, send this EMCY and enter fault
  bool abort_sdo = false;              // abort every SDO access to `abort_index` (0 = all)
  std::uint16_t abort_index = 0;
  std::uint32_t abort_code = 0x08000000;    // general error
  std::uint32_t drop_tpdo_every = 0;        // != 0: drop every k-th TPDO (1 = all)
  std::uint32_t drop_tpdo_after_syncs = 0;  //   once this many SYNCs passed in operation enabled
  std::uint16_t fault_at_start =
      0;  // != 0: power on in fault with this EMCY; resets do not clear it
  std::uint32_t delay_tpdo_us = 0;  // != 0: send each TPDO this late
  bool malformed = false;           // TPDO1 cut to 3 bytes, heartbeat sent 2 bytes long
};

class Drive {
 public:
  explicit Drive(const DriveConfig& cfg) noexcept;

  // Power-up: builds the dictionary, sends the boot-up frame, enters
  // pre-operational. Also what NMT reset node / reset communication do. Call it
  // first: before it the dictionary is empty and SDOs abort with 0x06020000.
  void power_on(std::uint64_t now_us, Outbox& out) noexcept;
  // Handles one received frame (frames for other nodes are ignored).
  void on_frame(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept;
  // Time-driven duties: heartbeat production, delayed TPDOs, heartbeat consumer.
  void on_tick(std::uint64_t now_us, Outbox& out) noexcept;
  // Earliest time on_tick() has something to do (UINT64_MAX = nothing pending).
  std::uint64_t next_deadline_us() const noexcept;

  void set_faults(const FaultPlan& p) noexcept { faults_ = p; }
  // Sends EMCY `code` and enters fault (T13 -> T14) now.
  void raise_fault(std::uint16_t code, Outbox& out) noexcept;

  std::uint8_t node() const noexcept { return cfg_.node; }
  NmtState nmt_state() const noexcept { return nmt_; }
  DriveState state() const noexcept { return state_; }
  std::uint16_t statusword() const noexcept;
  std::int32_t position() const noexcept;
  double velocity() const noexcept { return vel_; }
  const ObjectDictionary& od() const noexcept { return od_; }
  std::uint32_t tpdos_sent() const noexcept { return tpdos_sent_; }
  const Traits& traits() const noexcept { return traits_; }

 private:
  void build_dictionary() noexcept;
  void send_heartbeat(Outbox& out, std::uint8_t state) noexcept;
  void dispatch(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept;
  void on_nmt(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept;
  void on_sync(std::uint64_t now_us, Outbox& out) noexcept;
  void on_sdo(const CanFrame& f, Outbox& out) noexcept;
  // The segmented upload of 0x1008 (personalities with a device name); true
  // when `f` was part of it (answered in `out`).
  bool on_segmented(const CanFrame& f, Outbox& out) noexcept;
  std::uint32_t write_pdo_object(OdEntry& e, std::uint32_t value) noexcept;  // 0 = accepted
  void check_sync_period(Outbox& out) noexcept;  // ms-period: 0x1006 vs 0x60C2
  void on_rpdo(int n, const CanFrame& f, Outbox& out) noexcept;
  void apply_rpdo(int n) noexcept;
  void send_tpdo(int n, std::uint64_t now_us, Outbox& out) noexcept;
  void send_emcy(std::uint16_t code, Outbox& out) noexcept;
  // SDO write checks (CiA 301 PDO rules, value ranges); 0 = accepted.
  std::uint32_t write_object(OdEntry& e, std::uint32_t value) noexcept;
  std::uint32_t check_mapping_entry(bool rpdo, std::uint32_t entry) const noexcept;
  void apply_controlword(std::uint16_t cw) noexcept;
  void step_motor(Outbox& out) noexcept;
  void publish() noexcept;  // statusword / position / velocity into the dictionary
  double period_s() const noexcept;

  DriveConfig cfg_;
  Traits traits_{};
  FaultPlan faults_{};
  ObjectDictionary od_{};
  NmtState nmt_ = NmtState::kBootUp;
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  std::uint16_t last_cw_ = 0;
  double pos_ = 0.0;
  double vel_ = 0.0;
  bool following_error_ = false;
  bool limit_active_ = false;
  std::uint64_t now_us_ = 0;  // time of the latest call (for SDO-triggered timers)
  std::uint64_t next_heartbeat_us_ = 0;
  std::uint64_t consumer_last_us_ = 0;
  bool consumer_seen_ = false;
  bool consumer_lost_ = false;
  bool error_reset_pending_ = false;
  bool reset_armed_ = false;         // boots-in-fault: bit 7 rose at reset_edge_us_
  std::uint64_t reset_edge_us_ = 0;  //   and must be held 1 ms before the reset acts
  bool seg_active_ = false;          // segmented upload of 0x1008 in progress
  std::uint8_t seg_toggle_ = 0;
  std::uint8_t seg_pos_ = 0;
  std::uint64_t last_sync_us_ = 0;  // SYNC interval: the period when 0x60C2 is absent
  std::uint32_t sync_dt_us_ = 0;
  std::uint32_t syncs_enabled_ = 0;
  std::uint32_t syncs_in_op_ = 0;  // SYNCs seen in operation enabled since power-on
  std::uint32_t tpdo_count_ = 0;
  std::uint32_t tpdos_sent_ = 0;
  std::array<std::uint32_t, 4> tpdo_sync_count_{};
  struct PendingRpdo {
    bool valid = false;
    std::uint8_t len = 0;
    std::uint8_t data[8] = {};
  };
  std::array<PendingRpdo, 4> rpdo_pending_{};
  struct Delayed {
    std::uint64_t due_us = 0;
    CanFrame frame{};
  };
  std::array<Delayed, 16> delayed_{};
  std::size_t delayed_count_ = 0;
};

}  // namespace tissueq::firmware_if
