#pragma once
// CiA 301 frame codec: NMT, SYNC, EMCY, PDO, heartbeat (SDO is in sdo.hpp).
//
// Every function is pure, noexcept, allocation-free and real-time safe.
// Encoders return kOk for in-range arguments (node 1..127, PDO number 1..4,
// len <= 8) and kBadValue otherwise, leaving `out` untouched. Decoders return kOk
// and fill `out`, or the first problem found (id, then length, then reserved bits,
// then values); they read at most f.len <= 8 bytes, whatever the frame holds.
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"

namespace tissueq::firmware_if {

// Function codes (CiA 301 pre-defined connection set, COB-ID = base + node id).
namespace cob {
inline constexpr std::uint32_t kNmt = 0x000;
inline constexpr std::uint32_t kSync = 0x080;
inline constexpr std::uint32_t kEmcy = 0x080;  // + node 1..127
inline constexpr std::uint32_t kTpdo1 = 0x180;
inline constexpr std::uint32_t kRpdo1 = 0x200;
inline constexpr std::uint32_t kSdoTx = 0x580;  // server -> client (drive answers)
inline constexpr std::uint32_t kSdoRx = 0x600;  // client -> server (master requests)
inline constexpr std::uint32_t kHeartbeat = 0x700;
// TPDOn = 0x180 + 0x100*(n-1), RPDOn = 0x200 + 0x100*(n-1), n = 1..4.
constexpr std::uint32_t tpdo(int n) noexcept {
  return kTpdo1 + 0x100u * static_cast<std::uint32_t>(n - 1);
}
constexpr std::uint32_t rpdo(int n) noexcept {
  return kRpdo1 + 0x100u * static_cast<std::uint32_t>(n - 1);
}
}  // namespace cob

constexpr bool valid_node(int node) noexcept {
  return node >= 1 && node <= 127;
}

enum class FrameKind : std::uint8_t {
  kUnknown,
  kNmt,
  kSync,
  kEmcy,
  kTpdo,
  kRpdo,
  kSdoResponse,
  kSdoRequest,
  kHeartbeat
};

// Which CANopen object a frame's COB-ID names. `node` is 0 for NMT/SYNC, `pdo`
// 1..4 for PDOs (0 otherwise). kUnknown for non-CANopen frames or ids outside
// the pre-defined set (e.g. TIME 0x100, LSS).
struct FrameClass {
  FrameKind kind = FrameKind::kUnknown;
  std::uint8_t node = 0;
  std::uint8_t pdo = 0;
};
FrameClass classify(const CanFrame& f) noexcept;

// ---- NMT (0x000, 2 bytes: command, node id 0 = all) ----
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82
};
struct Nmt {
  NmtCommand command = NmtCommand::kStart;
  std::uint8_t node = 0;  // 0 = every node
};
Result encode_nmt(const Nmt& m, CanFrame& out) noexcept;
Result decode_nmt(const CanFrame& f, Nmt& out) noexcept;

// ---- SYNC (0x080, 0 bytes, or 1 byte counter 1..240) ----
struct Sync {
  std::uint8_t counter = 0;  // 0 = no counter byte
};
Result encode_sync(const Sync& m, CanFrame& out) noexcept;
Result decode_sync(const CanFrame& f, Sync& out) noexcept;

// ---- EMCY (0x080 + node, 8 bytes: u16 code, u8 error register, 5 vendor) ----
namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;  // error reset / no error
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kCommunication = 0x8100;
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kHeartbeatError = 0x8130;         // life guard / heartbeat
inline constexpr std::uint16_t kBusOffRecovered = 0x8140;        // recovered from bus off
inline constexpr std::uint16_t kPdoLength = 0x8210;              // PDO not processed, length
inline constexpr std::uint16_t kFollowingError = 0x8611;         // CiA 402 following error
inline constexpr std::uint16_t kSoftwarePositionLimit = 0x8612;  // CiA 402 ref limit
}  // namespace emcy_code
struct Emcy {
  std::uint8_t node = 0;
  std::uint16_t code = 0;
  std::uint8_t error_register = 0;  // 0x1001
  std::uint8_t vendor[5] = {0, 0, 0, 0, 0};
};
Result encode_emcy(const Emcy& m, CanFrame& out) noexcept;
Result decode_emcy(const CanFrame& f, Emcy& out) noexcept;

// ---- heartbeat (0x700 + node, 1 byte NMT state; 0x00 = boot-up) ----
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F
};
struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state = NmtState::kBootUp;
};
Result encode_heartbeat(const Heartbeat& m, CanFrame& out) noexcept;
Result decode_heartbeat(const CanFrame& f, Heartbeat& out) noexcept;

// ---- PDO (raw): TPDO/RPDO n = 1..4, 0..8 data bytes ----
struct Pdo {
  std::uint8_t node = 0;
  std::uint8_t number = 1;  // 1..4
  bool transmit = true;     // true = TPDO (drive -> master), false = RPDO
  std::uint8_t len = 0;
  std::uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};
Result encode_pdo(const Pdo& m, CanFrame& out) noexcept;
Result decode_pdo(const CanFrame& f, Pdo& out) noexcept;

// ---- the default CSP mapping (docs/protocol.md) ----
// RPDO1 = controlword 0x6040 (u16) + target position 0x607A (i32), 6 bytes.
// TPDO1 = statusword 0x6041 (u16) + position actual 0x6064 (i32), 6 bytes.
struct CspCommand {
  std::uint8_t node = 0;
  std::uint16_t controlword = 0;
  std::int32_t target_position = 0;
};
struct CspFeedback {
  std::uint8_t node = 0;
  std::uint16_t statusword = 0;
  std::int32_t position_actual = 0;
};
Result encode_rpdo1(const CspCommand& m, CanFrame& out) noexcept;
Result decode_rpdo1(const CanFrame& f, CspCommand& out) noexcept;
Result encode_tpdo1(const CspFeedback& m, CanFrame& out) noexcept;
Result decode_tpdo1(const CanFrame& f, CspFeedback& out) noexcept;

}  // namespace tissueq::firmware_if
