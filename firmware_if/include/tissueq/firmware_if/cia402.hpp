#pragma once
// CiA 402 (drives and motion control) objects, controlword commands, statusword
// states, and the drive's power state machine as a pure transition function.
// Pure, noexcept, allocation-free, real-time safe.
#include <cstdint>

namespace tissueq::firmware_if {

// Object indices (CiA 301 communication area and CiA 402 profile area).
namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kSyncPeriod = 0x1006;  // communication cycle period, us
inline constexpr std::uint16_t kDeviceName = 0x1008;  // visible string
inline constexpr std::uint16_t kGuardTime = 0x100C;   // node guarding, ms
inline constexpr std::uint16_t kLifeTimeFactor = 0x100D;
inline constexpr std::uint16_t kConsumerHeartbeat = 0x1016;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;
inline constexpr std::uint16_t kIdentity = 0x1018;
inline constexpr std::uint16_t kRpdoComm = 0x1400;     // + n-1
inline constexpr std::uint16_t kRpdoMapping = 0x1600;  // + n-1
inline constexpr std::uint16_t kTpdoComm = 0x1800;     // + n-1
inline constexpr std::uint16_t kTpdoMapping = 0x1A00;  // + n-1
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kFollowingErrorWindow = 0x6065;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTargetPosition = 0x607A;
inline constexpr std::uint16_t kSoftwareLimits = 0x607D;  // sub 1 min, sub 2 max
inline constexpr std::uint16_t kMaxMotorSpeed = 0x6080;
inline constexpr std::uint16_t kInterpolationPeriod = 0x60C2;  // sub 1 value, sub 2 exp
inline constexpr std::uint16_t kMaxAcceleration = 0x60C5;
inline constexpr std::uint16_t kSupportedModes = 0x6502;  // bit 7: CSP
inline constexpr std::uint32_t kModeBitCsp = 1u << 7;
inline constexpr std::uint32_t kPdoNoRtr = 0x40000000u;     // COB-ID bit 30 (TPDO: no RTR)
inline constexpr std::uint32_t kDeviceProfile402 = 0x0192;  // 0x1000 low 16 bits
inline constexpr std::uint32_t kPdoInvalid = 0x80000000u;   // COB-ID bit 31
inline constexpr std::uint32_t kPdoExtended = 0x20000000u;  // COB-ID bit 29
inline constexpr std::int8_t kModeCsp = 8;
// A PDO mapping entry: 0xIIIISSLL (index, sub-index, length in bits).
constexpr std::uint32_t map_entry(std::uint16_t index, std::uint8_t sub,
                                  std::uint8_t bits) noexcept {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
}
}  // namespace od

// Controlword (0x6040) bits 0..3 and 7: switch on, enable voltage, quick stop
// (active low), enable operation, fault reset (rising edge).
namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kFaultReset = 0x0080;  // acts on the 0 -> 1 edge of bit 7
}  // namespace controlword

// Statusword (0x6041) bits beyond the state bits.
namespace statusword {
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;
inline constexpr std::uint16_t kInternalLimit = 1u << 11;
inline constexpr std::uint16_t kFollowsTarget = 1u << 12;   // CSP: drive follows 0x607A
inline constexpr std::uint16_t kFollowingError = 1u << 13;  // CSP: following error
}  // namespace statusword

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown
};
const char* to_string(DriveState s) noexcept;

// The eight states by mask/value on statusword bits 0,1,2,3,5,6 (CiA 402 table
// 30); kUnknown when no pattern matches.
DriveState decode_state(std::uint16_t statusword) noexcept;
// The state bits a drive in state `s` reports (kUnknown -> 0).
std::uint16_t encode_state(DriveState s) noexcept;

enum class DriveCommand : std::uint8_t {
  kNone,
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kFaultReset
};
// Decodes a controlword given the previous one (needed for the fault-reset edge).
// Bit 7 held high without an edge decodes to kNone. Disable operation has the
// same pattern as switch on (0x07); the state machine tells them apart.
DriveCommand decode_command(std::uint16_t controlword, std::uint16_t previous) noexcept;

// The drive's power state machine (CiA 402 figure 32). `motion_stopped` tells a
// QuickStopActive drive that its quick-stop ramp ended (transition 12).
// NotReadyToSwitchOn moves on by itself (T1) and FaultReactionActive to Fault
// (T14); entering fault from any state (T13) is the drive's own decision and is
// not in this function.
DriveState next_state(DriveState s, DriveCommand c, bool motion_stopped) noexcept;

}  // namespace tissueq::firmware_if
