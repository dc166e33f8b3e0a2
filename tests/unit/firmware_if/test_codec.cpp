#include <gtest/gtest.h>

#include "tissueq/firmware_if/codec.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;

namespace {
CanFrame frame(std::uint32_t id, std::initializer_list<int> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (int b : bytes) f.data[i++] = static_cast<std::uint8_t>(b);
  return f;
}
}  // namespace

TEST(Codec, ClassifiesThePredefinedConnectionSet) {
  EXPECT_EQ(fi::classify(frame(0x000, {1, 0})).kind, fi::FrameKind::kNmt);
  EXPECT_EQ(fi::classify(frame(0x080, {})).kind, fi::FrameKind::kSync);
  const auto e = fi::classify(frame(0x083, {}));
  EXPECT_EQ(e.kind, fi::FrameKind::kEmcy);
  EXPECT_EQ(e.node, 3);
  const auto t3 = fi::classify(frame(0x384, {}));
  EXPECT_EQ(t3.kind, fi::FrameKind::kTpdo);
  EXPECT_EQ(t3.pdo, 3);
  EXPECT_EQ(t3.node, 4);
  const auto r4 = fi::classify(frame(0x57F, {}));
  EXPECT_EQ(r4.kind, fi::FrameKind::kRpdo);
  EXPECT_EQ(r4.pdo, 4);
  EXPECT_EQ(fi::classify(frame(0x581, {})).kind, fi::FrameKind::kSdoResponse);
  EXPECT_EQ(fi::classify(frame(0x601, {})).kind, fi::FrameKind::kSdoRequest);
  EXPECT_EQ(fi::classify(frame(0x701, {})).kind, fi::FrameKind::kHeartbeat);
  EXPECT_EQ(fi::classify(frame(0x100, {})).kind, fi::FrameKind::kUnknown);  // TIME
  EXPECT_EQ(fi::classify(frame(0x700, {})).kind, fi::FrameKind::kUnknown);  // node 0
  CanFrame ext = frame(0x181, {});
  ext.flags = fi::frame_flag::kExtended;
  EXPECT_EQ(fi::classify(ext).kind, fi::FrameKind::kUnknown);
}

TEST(Codec, NmtRoundTripAndValidation) {
  CanFrame f;
  ASSERT_EQ(fi::encode_nmt({fi::NmtCommand::kResetNode, 5}, f), Result::kOk);
  EXPECT_EQ(f.id, 0u);
  EXPECT_EQ(f.len, 2);
  EXPECT_EQ(f.data[0], 0x81);
  EXPECT_EQ(f.data[1], 5);
  fi::Nmt m;
  ASSERT_EQ(fi::decode_nmt(f, m), Result::kOk);
  EXPECT_EQ(m.command, fi::NmtCommand::kResetNode);
  EXPECT_EQ(m.node, 5);
  EXPECT_EQ(fi::decode_nmt(frame(0, {0x03, 0}), m), Result::kBadValue);
  EXPECT_EQ(fi::decode_nmt(frame(0, {0x01}), m), Result::kBadLength);
  EXPECT_EQ(fi::decode_nmt(frame(0, {0x01, 0x80}), m), Result::kBadValue);
  EXPECT_EQ(fi::decode_nmt(frame(1, {0x01, 0}), m), Result::kWrongId);
  EXPECT_EQ(fi::encode_nmt({static_cast<fi::NmtCommand>(9), 0}, f), Result::kBadValue);
}

TEST(Codec, SyncWithAndWithoutCounter) {
  CanFrame f;
  fi::Sync s;
  ASSERT_EQ(fi::encode_sync({}, f), Result::kOk);
  EXPECT_EQ(f.id, 0x80u);
  EXPECT_EQ(f.len, 0);
  ASSERT_EQ(fi::encode_sync({240}, f), Result::kOk);
  ASSERT_EQ(fi::decode_sync(f, s), Result::kOk);
  EXPECT_EQ(s.counter, 240);
  EXPECT_EQ(fi::encode_sync({241}, f), Result::kBadValue);
  EXPECT_EQ(fi::decode_sync(frame(0x80, {0}), s), Result::kBadValue);
  EXPECT_EQ(fi::decode_sync(frame(0x80, {1, 2}), s), Result::kBadLength);
}

TEST(Codec, EmcyCarriesCodeRegisterAndVendorBytes) {
  fi::Emcy e;
  e.node = 2;
  e.code = fi::emcy_code::kFollowingError;
  e.error_register = 0x21;
  e.vendor[4] = 0xAB;
  CanFrame f;
  ASSERT_EQ(fi::encode_emcy(e, f), Result::kOk);
  EXPECT_EQ(f.id, 0x82u);
  EXPECT_EQ(f.data[0], 0x11);
  EXPECT_EQ(f.data[1], 0x86);
  EXPECT_EQ(f.data[2], 0x21);
  EXPECT_EQ(f.data[7], 0xAB);
  fi::Emcy d;
  ASSERT_EQ(fi::decode_emcy(f, d), Result::kOk);
  EXPECT_EQ(d.node, 2);
  EXPECT_EQ(d.code, 0x8611);
  f.len = 7;
  EXPECT_EQ(fi::decode_emcy(f, d), Result::kBadLength);
  EXPECT_EQ(fi::decode_emcy(frame(0x80, {0, 0, 0, 0, 0, 0, 0, 0}), d), Result::kWrongId);
}

TEST(Codec, HeartbeatStatesAndToggleBit) {
  CanFrame f;
  ASSERT_EQ(fi::encode_heartbeat({4, fi::NmtState::kPreOperational}, f), Result::kOk);
  EXPECT_EQ(f.id, 0x704u);
  EXPECT_EQ(f.data[0], 0x7F);
  fi::Heartbeat h;
  ASSERT_EQ(fi::decode_heartbeat(frame(0x701, {0x00}), h), Result::kOk);
  EXPECT_EQ(h.state, fi::NmtState::kBootUp);
  EXPECT_EQ(fi::decode_heartbeat(frame(0x701, {0x85}), h), Result::kReservedBits);
  EXPECT_EQ(fi::decode_heartbeat(frame(0x701, {0x06}), h), Result::kBadValue);
  EXPECT_EQ(fi::decode_heartbeat(frame(0x701, {0x05, 0}), h), Result::kBadLength);
}

TEST(Codec, DefaultPdosAreSixBytesLittleEndian) {
  CanFrame f;
  ASSERT_EQ(fi::encode_rpdo1({3, 0x000F, -2}, f), Result::kOk);
  EXPECT_EQ(f.id, 0x203u);
  ASSERT_EQ(f.len, 6);
  const std::uint8_t want[6] = {0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  fi::CspCommand c;
  ASSERT_EQ(fi::decode_rpdo1(f, c), Result::kOk);
  EXPECT_EQ(c.target_position, -2);
  ASSERT_EQ(fi::encode_tpdo1({1, 0x1237, 0x01020304}, f), Result::kOk);
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.data[2], 0x04);
  EXPECT_EQ(f.data[5], 0x01);
  fi::CspFeedback fb;
  ASSERT_EQ(fi::decode_tpdo1(f, fb), Result::kOk);
  EXPECT_EQ(fb.statusword, 0x1237);
  EXPECT_EQ(fb.position_actual, 0x01020304);
  f.len = 5;
  EXPECT_EQ(fi::decode_tpdo1(f, fb), Result::kBadLength);
  EXPECT_EQ(fi::decode_tpdo1(frame(0x281, {0, 0, 0, 0, 0, 0}), fb), Result::kWrongId);
  EXPECT_EQ(fi::encode_tpdo1({0, 0, 0}, f), Result::kBadValue);
}

TEST(Codec, RawPdoAndNonCanopenFrames) {
  fi::Pdo p;
  p.node = 9;
  p.number = 2;
  p.transmit = false;
  p.len = 3;
  p.data[2] = 7;
  CanFrame f;
  ASSERT_EQ(fi::encode_pdo(p, f), Result::kOk);
  EXPECT_EQ(f.id, 0x309u);
  fi::Pdo d;
  ASSERT_EQ(fi::decode_pdo(f, d), Result::kOk);
  EXPECT_FALSE(d.transmit);
  EXPECT_EQ(d.number, 2);
  EXPECT_EQ(d.data[2], 7);
  f.flags = fi::frame_flag::kRemote;
  EXPECT_EQ(fi::decode_pdo(f, d), Result::kNotCanopen);
  p.number = 5;
  EXPECT_EQ(fi::encode_pdo(p, f), Result::kBadValue);
}

TEST(Codec, LengthAboveEightIsRejectedNotRead) {
  CanFrame f = frame(0x181, {1, 2, 3, 4, 5, 6});
  f.len = 200;  // a corrupted DLC must not make any decoder read past data[8]
  fi::Pdo p;
  fi::CspFeedback fb;
  fi::Emcy e;
  EXPECT_EQ(fi::decode_pdo(f, p), Result::kBadLength);
  EXPECT_EQ(fi::decode_tpdo1(f, fb), Result::kBadLength);
  f.id = 0x81;
  EXPECT_EQ(fi::decode_emcy(f, e), Result::kBadLength);
}
