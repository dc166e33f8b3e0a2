// PdoLayout: the codec by the mapping read back; SdoSequencer step flags.
#include <gtest/gtest.h>

#include "tissueq/firmware_if/master.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"

namespace fi = tissueq::firmware_if;
using fi::Result;

TEST(PdoLayout, DefaultLayoutsEncodeAndDecodeLikeTheFastPaths) {
  fi::CanFrame a, b;
  ASSERT_EQ(fi::encode_csp_rpdo(fi::default_rpdo1(3), 0x0F, -123456, a), Result::kOk);
  ASSERT_EQ(fi::encode_rpdo1({3, 0x0F, -123456}, b), Result::kOk);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.len, b.len);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a.data[i], b.data[i]) << i;
  ASSERT_EQ(fi::encode_tpdo1({3, 0x1237, 987654}, b), Result::kOk);
  fi::CspFeedback fb;
  ASSERT_EQ(fi::decode_csp_tpdo(fi::default_tpdo1(3), b, fb), Result::kOk);
  EXPECT_EQ(fb.statusword, 0x1237);
  EXPECT_EQ(fb.position_actual, 987654);
}

TEST(PdoLayout, AnyOffsetsUpToEightBytes) {
  // TPDO3 with a mode display byte first, position, then statusword: 7 bytes.
  const std::uint32_t m[3] = {0x60610008, 0x60640020, 0x60410010};
  fi::PdoLayout l;
  ASSERT_EQ(fi::layout_from_mapping(0x40000383u, m, 3, l), Result::kOk);
  EXPECT_EQ(l.cob_id, 0x383);
  EXPECT_EQ(l.len, 7);
  EXPECT_TRUE(fi::carries_csp_feedback(l));
  EXPECT_FALSE(fi::carries_csp_command(l));
  fi::CanFrame f;
  f.id = 0x383;
  f.len = 7;
  const std::uint8_t d[7] = {8, 0x10, 0x32, 0x54, 0x76, 0x37, 0x12};
  for (int i = 0; i < 7; ++i) f.data[i] = d[i];
  fi::CspFeedback fb;
  ASSERT_EQ(fi::decode_csp_tpdo(l, f, fb), Result::kOk);
  EXPECT_EQ(fb.position_actual, 0x76543210);
  EXPECT_EQ(fb.statusword, 0x1237);
  f.len = 6;
  EXPECT_EQ(fi::decode_csp_tpdo(l, f, fb), Result::kBadLength);
  f.len = 7;
  f.id = 0x183;
  EXPECT_EQ(fi::decode_csp_tpdo(l, f, fb), Result::kWrongId);
  // Eight bytes fit, nine do not; lengths must be whole bytes.
  const std::uint32_t eight[3] = {0x60400010, 0x607A0020, 0x20000010};  // + a vendor u16
  EXPECT_EQ(fi::layout_from_mapping(0x403, eight, 3, l), Result::kOk);
  EXPECT_EQ(l.len, 8);
  const std::uint32_t nine[3] = {0x60400010, 0x607A0020, 0x606C0020};
  EXPECT_EQ(fi::layout_from_mapping(0x403, nine, 3, l), Result::kBadValue);
  const std::uint32_t bits[1] = {0x60400004};
  EXPECT_EQ(fi::layout_from_mapping(0x403, bits, 1, l), Result::kBadValue);
  // An RPDO at other offsets: other bytes zero.
  const std::uint32_t rx[3] = {0x60600008, 0x607A0020, 0x60400010};
  ASSERT_EQ(fi::layout_from_mapping(0x402, rx, 3, l), Result::kOk);
  ASSERT_EQ(fi::encode_csp_rpdo(l, 0x000F, 0x01020304, f), Result::kOk);
  EXPECT_EQ(f.id, 0x402u);
  EXPECT_EQ(f.len, 7);
  const std::uint8_t want[7] = {0, 4, 3, 2, 1, 0x0F, 0};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  const std::uint32_t no_target[1] = {0x60400010};
  ASSERT_EQ(fi::layout_from_mapping(0x402, no_target, 1, l), Result::kOk);
  EXPECT_EQ(fi::encode_csp_rpdo(l, 0x0F, 0, f), Result::kBadValue);
}

TEST(SdoSequencerFlags, OptionalAbsentAndRefusedStepsAreSkippedWithTheirGroup) {
  namespace flag = fi::step_flag;
  const fi::SdoStep steps[5] = {
      {false, 0x1018, 2, 0, 0, 0, 0, flag::kOptional, 0},
      {true, 0x1400, 1, 4, 0x80000201u, 0, 0, flag::kRefusalOk, 1},
      {true, 0x1600, 0, 1, 0, 0, 0, flag::kRefusalOk, 1},
      {true, 0x1017, 0, 2, 20, 0, 0, 0, 0},
      {false, 0x1018, 1, 0, 0, 0, 0, 0, 0},
  };
  fi::SdoSequencer q(1000);
  q.start(1, steps, 5);
  fi::CanFrame tx;
  bool send = false;
  ASSERT_EQ(q.step(nullptr, 0, tx, send), fi::SdoSequencer::State::kRunning);
  auto answer = [&](fi::Sdo m) {
    fi::CanFrame f;
    EXPECT_EQ(fi::encode_sdo_response(1, m, f), Result::kOk);
    return q.step(&f, 0, tx, send);
  };
  answer({fi::SdoCommand::kAbort, 0x1018, 2, 0, fi::abort_code::kNoSubIndex});
  answer({fi::SdoCommand::kAbort, 0x1400, 1, 0, fi::abort_code::kReadOnly});
  // The group's second step is skipped: the next request is 0x1017.
  EXPECT_EQ(fi::get_u16(tx.data + 1), 0x1017);
  answer({fi::SdoCommand::kDownloadResponse, 0x1017, 0, 0, 0});
  // A mandatory step's abort fails the plan.
  EXPECT_EQ(answer({fi::SdoCommand::kAbort, 0x1018, 1, 0, fi::abort_code::kNoSubIndex}),
            fi::SdoSequencer::State::kFailed);
  EXPECT_EQ(q.outcome(0), fi::StepOutcome::kAbsent);
  EXPECT_EQ(q.outcome(1), fi::StepOutcome::kRefused);
  EXPECT_EQ(q.value(1), fi::abort_code::kReadOnly);
  EXPECT_EQ(q.outcome(2), fi::StepOutcome::kSkipped);
  EXPECT_EQ(q.outcome(3), fi::StepOutcome::kDone);
  EXPECT_EQ(q.failed_step(), 4u);
}
