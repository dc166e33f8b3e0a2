#pragma once
// The axis configuration of the CAN arm: which drive moves which grasper axis,
// and how metres in the robot base frame become drive position counts.
//
//   counts = offset_counts + sign * round(metres * counts_per_m)
//
// Pure, noexcept, no allocation; the conversions are real-time safe.
#include <array>
#include <cstdint>
#include <optional>

#include "tissueq/firmware_if/drive_facts.hpp"
#include "tissueq/hal/types.hpp"
#include "tissueq/hal_can/jaw.hpp"
#include "tissueq/kinematics/arm_kinematics.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::hal_can {

// Identity values a deployer may pin per axis (0x1018:1..3). Unset fields are
// not compared; by default nothing is (CiA 301 makes 0x1018:2..4 optional and
// masters that compare them by default refuse conformant drives).
struct IdentityExpect {
  std::optional<std::uint32_t> vendor_id;     // 0x1018:1
  std::optional<std::uint32_t> product_code;  // 0x1018:2 (must then exist)
  std::optional<std::uint32_t> revision;      // 0x1018:3 (must then exist)
};

// A drive's EDS/DCF digest (arm.axes[].eds), filled by the bring-up code
// (firmware_if_eds: eds::load_eds + eds::make_drive_facts; hal_can parses
// nothing). A copy, fixed-size, so a CanArmConfig stays a plain value with no
// pointer to keep alive. facts.loaded false (the default): no EDS, and the
// start-up plan is the one without (probe and refusals by the drive's answers).
struct AxisEds {
  firmware_if::DriveFacts facts{};
  std::array<char, 160> file{};  // the path as configured, named in failure lines
};

// Fills `e` with `facts` and `file` (cut to 159 characters). Real-time safe.
void set_axis_eds(AxisEds& e, const firmware_if::DriveFacts& facts, const char* file) noexcept;

// One drive axis. Its unit is its joint's (kinematics::AxisRole): metres for
// x, y and insertion, radians for yaw and pitch, the jaw's own for a jaw; the
// fields named _m hold that unit (the names are from the cartesian arm).
struct AxisConfig {
  std::uint8_t node = 0;           // CANopen node id 1..127
  double counts_per_m = 1.0e6;     // drive counts per unit of the joint (> 0)
  int sign = 1;                    // +1 or -1: drive direction vs. the joint's
  std::int32_t offset_counts = 0;  // drive counts at joint 0 (the joint's zero offset)
  double min_m = -0.05;            // travel of the joint, its unit
  double max_m = 0.05;             //   (min_m < max_m); also written to 0x607D
  IdentityExpect expect{};         // start-up refuses a drive whose identity differs
  AxisEds eds{};                   // with facts: the start-up plan follows the EDS
};

struct CanArmConfig {
  // The axes in the kinematics' order (hal::ArmState::axes): cartesian
  // grasper 1 x, y, grasper 2 x, y on nodes 1..4; rcm yaw, pitch, insertion
  // [, jaw] of grasper 1, then grasper 2's. The first axis_count are used;
  // axis_count must be the kinematics' axes() (4 cartesian, 6 rcm, 7-8 jaws).
  std::array<AxisConfig, hal::kMaxAxes> axes{AxisConfig{1}, AxisConfig{2}, AxisConfig{3},
                                             AxisConfig{4}, AxisConfig{5}, AxisConfig{6},
                                             AxisConfig{7}, AxisConfig{8}};
  int axis_count = hal::kAxes;
  kinematics::ArmKinematicsConfig kinematics{};  // cartesian (the default) or rcm
  // The jaw axes' commands (rcm with jaw: true; jaw.hpp): close before the
  // first episode, hold through safe stops, open only at a clean end.
  JawConfig jaw{};
  // Servo period: SYNC interval and 0x60C2. 2 ms (500 Hz): four CSP axes at
  // 1 kHz would need 97.5 % of a 1 Mbit/s bus (firmware_if::bus_load), refused.
  // Six (rcm) need 2.07 ms, eight 2.74 ms at 1 Mbit/s (firmware_if::min_period_us).
  std::uint32_t period_us = 2000;
  double bitrate = 1000000.0;                   // bit/s of the bus, for the bus-load check
  std::uint16_t heartbeat_ms = 20;              // drive heartbeat producer 0x1017
  std::uint32_t heartbeat_timeout_us = 60000;   // master consumer timeout (> heartbeat_ms)
  std::uint8_t max_missed_tpdo = 2;             // consecutive cycles without TPDO1 tolerated
  std::uint32_t following_error_window = 2000;  // 0x6065, counts
  std::uint32_t sdo_timeout_us = 100000;        // per SDO transfer
  std::uint32_t boot_timeout_us = 5000000;      // waiting for boot-up / heartbeat
  std::uint32_t enable_timeout_us = 2000000;    // CiA 402 enable sequence
  std::uint32_t fault_reset_cycles = 50;        // cycles a fault reset may take
  std::uint32_t shutdown_timeout_us = 1000000;  // quick stop + disable voltage acks
  // The master's own heartbeat (NMT heartbeat producer, COB-id 0x700 +
  // master_node, state operational), sent from CanMaster::step() and
  // read_cycle() every master_heartbeat_ms; each drive consumes it (0x1016:1 =
  // master_node << 16 | consumer_time_ms(), written and read back at
  // start-up, cleared at shutdown) and faults with EMCY 0x8130 when the
  // controller goes silent for that long (a crashed or killed controller stops
  // the arm). master_heartbeat_ms = 0: off (no heartbeat, 0x1016:1 = 0).
  // 0x7F: the highest node id, clear of the drives' ids (which start at 1).
  std::uint8_t master_node = 0x7F;
  std::uint16_t master_heartbeat_ms = 10;  // producer period
  // The drives' consumer time, ms; 0 (default): the same as the master's own
  // heartbeat_timeout_us (rounded up to ms): both sides then tolerate the same
  // silence of the other, and a configuration made for a slow bus or host
  // (larger heartbeat timeout) is tolerant in both directions.
  std::uint16_t master_heartbeat_timeout_ms = 0;
  // A drive without 0x60C2 (interpolation time period; optional in CiA 402)
  // interpolates over the SYNC period alone. false: such a drive is refused at
  // start-up, naming this field; true: accepted, said in interop_text().
  bool allow_sync_only = false;
  // true: every drive must supervise the master's heartbeat (0x1016 consumer),
  // a drive without 0x1016 is refused at start-up. false (default): such a
  // drive runs without it (said in interop_text()); it then keeps its last
  // target if the controller dies, until its own fault handling acts.
  bool require_drive_supervision = false;
};

// The consumer time written to the drives' 0x1016:1, ms: master_heartbeat_timeout_ms,
// or (0) heartbeat_timeout_us rounded up to ms, at most 65535. Real-time safe.
std::uint16_t consumer_time_ms(const CanArmConfig& c) noexcept;

// The shortest servo period this configuration's bus carries (axis_count
// drives, the master heartbeat's frames included): firmware_if::min_period_us.
// 0: none. Real-time safe.
std::uint32_t min_period_us(const CanArmConfig& c) noexcept;

// ok, or error(kInvalidArgument) for: axis_count outside 1..hal::kMaxAxes or
// not the kinematics' axes(), kinematics that do not configure, node
// outside 1..127 or repeated, counts_per_m
// not finite and > 0, sign not +-1, min_m >= max_m, a limit outside int32 counts,
// period 0, heartbeat_ms 0 or timeout <= heartbeat period, window 0, a
// worst-case bus load above firmware_if::kMaxBusLoad (70 %) at period and bitrate
// (the master heartbeat's frames included), or, with master_heartbeat_ms != 0:
// master_node outside 1..127 or equal to a drive's node, or a consumer time
// not above master_heartbeat_ms + one period (the heartbeat leaves with a
// cycle, so up to one period late). With jaw axes also: jaw.closed or
// jaw.open outside a jaw axis' travel, jaw.speed or jaw.tolerance not finite
// and > 0, jaw.close_timeout_us 0.
rt::Status validate(const CanArmConfig& c) noexcept;

// Metres -> counts. ok; error(kInvalidArgument) for a non-finite value;
// error(kOutOfRange) outside [min_m, max_m] (counts then untouched).
rt::Status to_counts(const AxisConfig& a, double metres, std::int32_t& counts) noexcept;
// Counts -> metres (exact inverse of to_counts up to the rounding of one count).
double to_metres(const AxisConfig& a, std::int32_t counts) noexcept;
// The axis travel in counts, ordered (lo <= hi) whatever the sign: for 0x607D.
void limit_counts(const AxisConfig& a, std::int32_t& lo, std::int32_t& hi) noexcept;

}  // namespace tissueq::hal_can
