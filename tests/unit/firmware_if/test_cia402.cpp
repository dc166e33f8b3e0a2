#include <gtest/gtest.h>

#include "tissueq/firmware_if/cia402.hpp"

namespace fi = tissueq::firmware_if;
using fi::DriveCommand;
using fi::DriveState;

TEST(Cia402, StatuswordDecodesTheEightStates) {
  EXPECT_EQ(fi::decode_state(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(fi::decode_state(0x0250), DriveState::kSwitchOnDisabled);  // + remote, voltage
  EXPECT_EQ(fi::decode_state(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(fi::decode_state(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(fi::decode_state(0x1637), DriveState::kOperationEnabled);
  EXPECT_EQ(fi::decode_state(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(fi::decode_state(0x001F), DriveState::kFaultReactionActive);
  EXPECT_EQ(fi::decode_state(0x0218), DriveState::kFault);
  EXPECT_EQ(fi::decode_state(0x0001), DriveState::kUnknown);
  for (int s = 0; s < static_cast<int>(DriveState::kUnknown); ++s) {
    const auto st = static_cast<DriveState>(s);
    EXPECT_EQ(fi::decode_state(fi::encode_state(st)), st) << fi::to_string(st);
  }
}

TEST(Cia402, ControlwordCommands) {
  EXPECT_EQ(fi::decode_command(0x06, 0), DriveCommand::kShutdown);
  EXPECT_EQ(fi::decode_command(0x07, 0), DriveCommand::kSwitchOn);
  EXPECT_EQ(fi::decode_command(0x0F, 0), DriveCommand::kEnableOperation);
  EXPECT_EQ(fi::decode_command(0x02, 0), DriveCommand::kQuickStop);
  EXPECT_EQ(fi::decode_command(0x0B, 0), DriveCommand::kQuickStop);
  EXPECT_EQ(fi::decode_command(0x00, 0), DriveCommand::kDisableVoltage);
  EXPECT_EQ(fi::decode_command(0x0D, 0), DriveCommand::kDisableVoltage);
  EXPECT_EQ(fi::decode_command(0x80, 0x00), DriveCommand::kFaultReset);
  EXPECT_EQ(fi::decode_command(0x80, 0x80), DriveCommand::kNone);  // no edge
}

TEST(Cia402, EnableSequenceAndFaultReset) {
  DriveState s = fi::next_state(DriveState::kNotReadyToSwitchOn, DriveCommand::kNone, false);
  EXPECT_EQ(s, DriveState::kSwitchOnDisabled);
  EXPECT_EQ(fi::next_state(s, DriveCommand::kSwitchOn, false), s);  // must shut down first
  s = fi::next_state(s, DriveCommand::kShutdown, false);
  EXPECT_EQ(s, DriveState::kReadyToSwitchOn);
  s = fi::next_state(s, DriveCommand::kSwitchOn, false);
  EXPECT_EQ(s, DriveState::kSwitchedOn);
  s = fi::next_state(s, DriveCommand::kEnableOperation, false);
  EXPECT_EQ(s, DriveState::kOperationEnabled);
  EXPECT_EQ(fi::next_state(s, DriveCommand::kSwitchOn, false), DriveState::kSwitchedOn);
  EXPECT_EQ(fi::next_state(s, DriveCommand::kDisableVoltage, false), DriveState::kSwitchOnDisabled);
  s = fi::next_state(s, DriveCommand::kQuickStop, false);
  EXPECT_EQ(s, DriveState::kQuickStopActive);
  EXPECT_EQ(fi::next_state(s, DriveCommand::kQuickStop, false), DriveState::kQuickStopActive);
  EXPECT_EQ(fi::next_state(s, DriveCommand::kQuickStop, true), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(fi::next_state(DriveState::kFaultReactionActive, DriveCommand::kNone, false),
            DriveState::kFault);
  EXPECT_EQ(fi::next_state(DriveState::kFault, DriveCommand::kEnableOperation, false),
            DriveState::kFault);
  EXPECT_EQ(fi::next_state(DriveState::kFault, DriveCommand::kFaultReset, false),
            DriveState::kSwitchOnDisabled);
}
