#include "tissueq/firmware_if/cia402.hpp"

namespace tissueq::firmware_if {

const char* to_string(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return "not_ready_to_switch_on";
    case DriveState::kSwitchOnDisabled:
      return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready_to_switch_on";
    case DriveState::kSwitchedOn:
      return "switched_on";
    case DriveState::kOperationEnabled:
      return "operation_enabled";
    case DriveState::kQuickStopActive:
      return "quick_stop_active";
    case DriveState::kFaultReactionActive:
      return "fault_reaction_active";
    case DriveState::kFault:
      return "fault";
    case DriveState::kUnknown:
      break;
  }
  return "unknown";
}

DriveState decode_state(std::uint16_t sw) noexcept {
  const unsigned a = sw & 0x4Fu;  // bits 0,1,2,3,6
  const unsigned b = sw & 0x6Fu;  // bits 0,1,2,3,5,6
  if (a == 0x00) return DriveState::kNotReadyToSwitchOn;
  if (a == 0x40) return DriveState::kSwitchOnDisabled;
  if (b == 0x21) return DriveState::kReadyToSwitchOn;
  if (b == 0x23) return DriveState::kSwitchedOn;
  if (b == 0x27) return DriveState::kOperationEnabled;
  if (b == 0x07) return DriveState::kQuickStopActive;
  if (a == 0x0F) return DriveState::kFaultReactionActive;
  if (a == 0x08) return DriveState::kFault;
  return DriveState::kUnknown;
}

std::uint16_t encode_state(DriveState s) noexcept {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return 0x00;
    case DriveState::kSwitchOnDisabled:
      return 0x40;
    case DriveState::kReadyToSwitchOn:
      return 0x21;
    case DriveState::kSwitchedOn:
      return 0x23;
    case DriveState::kOperationEnabled:
      return 0x27;
    case DriveState::kQuickStopActive:
      return 0x07;
    case DriveState::kFaultReactionActive:
      return 0x0F;
    case DriveState::kFault:
      return 0x08;
    case DriveState::kUnknown:
      break;
  }
  return 0;
}

DriveCommand decode_command(std::uint16_t cw, std::uint16_t previous) noexcept {
  // CiA 402 table 28, in priority order: fault reset (edge), disable voltage
  // (bit 1 = 0), quick stop (bit 2 = 0), shutdown, switch on, enable operation.
  if ((cw & 0x80u) != 0) {
    return (previous & 0x80u) == 0 ? DriveCommand::kFaultReset : DriveCommand::kNone;
  }
  if ((cw & 0x02u) == 0) return DriveCommand::kDisableVoltage;
  if ((cw & 0x04u) == 0) return DriveCommand::kQuickStop;
  if ((cw & 0x01u) == 0) return DriveCommand::kShutdown;
  if ((cw & 0x08u) == 0) return DriveCommand::kSwitchOn;
  return DriveCommand::kEnableOperation;
}

DriveState next_state(DriveState s, DriveCommand c, bool motion_stopped) noexcept {
  using S = DriveState;
  using C = DriveCommand;
  switch (s) {
    case S::kNotReadyToSwitchOn:
      return S::kSwitchOnDisabled;  // T1
    case S::kSwitchOnDisabled:
      return c == C::kShutdown ? S::kReadyToSwitchOn : s;  // T2
    case S::kReadyToSwitchOn:
      if (c == C::kSwitchOn) return S::kSwitchedOn;                                    // T3
      if (c == C::kEnableOperation) return S::kOperationEnabled;                       // T3 + T4
      if (c == C::kDisableVoltage || c == C::kQuickStop) return S::kSwitchOnDisabled;  // T7
      return s;
    case S::kSwitchedOn:
      if (c == C::kEnableOperation) return S::kOperationEnabled;                       // T4
      if (c == C::kShutdown) return S::kReadyToSwitchOn;                               // T6
      if (c == C::kDisableVoltage || c == C::kQuickStop) return S::kSwitchOnDisabled;  // T10
      return s;
    case S::kOperationEnabled:
      if (c == C::kSwitchOn) return S::kSwitchedOn;              // T5 (disable operation)
      if (c == C::kShutdown) return S::kReadyToSwitchOn;         // T8
      if (c == C::kDisableVoltage) return S::kSwitchOnDisabled;  // T9
      if (c == C::kQuickStop) return S::kQuickStopActive;        // T11
      return s;
    case S::kQuickStopActive:
      // Quick stop option code 2 (the default): ramp down, then T12.
      if (c == C::kDisableVoltage || motion_stopped) return S::kSwitchOnDisabled;
      return s;
    case S::kFaultReactionActive:
      return S::kFault;  // T14
    case S::kFault:
      return c == C::kFaultReset ? S::kSwitchOnDisabled : s;  // T15
    case S::kUnknown:
      break;
  }
  return S::kNotReadyToSwitchOn;
}

}  // namespace tissueq::firmware_if
