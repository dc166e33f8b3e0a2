// SdoUpload: expedited and segmented SDO upload, byte by byte (CiA 301 7.2.4.3).
#include <gtest/gtest.h>

#include <cstring>

#include "tissueq/firmware_if/sdo_upload.hpp"

namespace fi = tissueq::firmware_if;
using State = fi::SdoUpload::State;

namespace {
fi::CanFrame answer(std::initializer_list<std::uint8_t> bytes, std::uint8_t node = 5) {
  fi::CanFrame f;
  f.id = 0x580 + node;
  f.len = 8;
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}
}  // namespace

TEST(SdoUpload, Expedited) {
  fi::SdoUpload u(1000);
  fi::CanFrame tx;
  ASSERT_EQ(u.start(5, 0x1017, 0, 0, tx), fi::Result::kOk);
  EXPECT_EQ(tx.id, 0x605u);
  EXPECT_EQ(tx.data[0], 0x40);
  EXPECT_EQ(tx.data[1], 0x17);
  EXPECT_EQ(tx.data[2], 0x10);
  bool send = true;
  EXPECT_EQ(u.on_frame(answer({0x4B, 0x17, 0x10, 0, 0x64, 0, 0, 0}), 10, tx, send), State::kDone);
  EXPECT_FALSE(send);
  EXPECT_EQ(u.value(), 100u);
  EXPECT_EQ(u.size(), 2u);
  EXPECT_FALSE(u.segmented());
  EXPECT_EQ(u.start(0, 0x1000, 0, 0, tx), fi::Result::kBadValue);  // node 0
}

TEST(SdoUpload, SegmentedWithToggleAndLastFlag) {
  fi::SdoUpload u(1000);
  fi::CanFrame tx;
  ASSERT_EQ(u.start(5, 0x1008, 0, 0, tx), fi::Result::kOk);
  bool send = false;
  // Initiate response: e = 0, s = 1, 10 bytes.
  EXPECT_EQ(u.on_frame(answer({0x41, 0x08, 0x10, 0, 10, 0, 0, 0}), 1, tx, send), State::kBusy);
  ASSERT_TRUE(send);
  EXPECT_EQ(tx.data[0], 0x60);  // upload segment request, toggle 0
  for (int i = 1; i < 8; ++i) EXPECT_EQ(tx.data[i], 0);
  EXPECT_EQ(u.indicated_size(), 10u);
  // 7 bytes, toggle 0, not last.
  EXPECT_EQ(u.on_frame(answer({0x00, 'd', 'r', 'i', 'v', 'e', ' ', 'n'}), 2, tx, send),
            State::kBusy);
  ASSERT_TRUE(send);
  EXPECT_EQ(tx.data[0], 0x70);  // toggle 1
  // 3 bytes (n = 4 unused), toggle 1, last.
  EXPECT_EQ(u.on_frame(answer({0x19, 'a', 'm', 'e', 0, 0, 0, 0}), 3, tx, send), State::kDone);
  EXPECT_FALSE(send);
  ASSERT_EQ(u.size(), 10u);
  EXPECT_EQ(std::memcmp(u.data(), "drive name", 10), 0);
  EXPECT_TRUE(u.segmented());
  EXPECT_FALSE(u.truncated());
}

TEST(SdoUpload, WrongToggleIsAbortedByTheClient) {
  fi::SdoUpload u(1000);
  fi::CanFrame tx;
  ASSERT_EQ(u.start(5, 0x1008, 0, 0, tx), fi::Result::kOk);
  bool send = false;
  u.on_frame(answer({0x40, 0x08, 0x10, 0, 0, 0, 0, 0}), 1, tx, send);  // size not indicated
  ASSERT_TRUE(send);
  EXPECT_EQ(u.on_frame(answer({0x10, 'x', 0, 0, 0, 0, 0, 0}), 2, tx, send), State::kAborted);
  ASSERT_TRUE(send);
  EXPECT_EQ(tx.data[0], 0x80);
  EXPECT_EQ(fi::get_u32(tx.data + 4), 0x05030000u);
  EXPECT_EQ(u.abort_code(), 0x05030000u);
}

TEST(SdoUpload, ServerAbortTimeoutAndMismatch) {
  fi::SdoUpload u(1000);
  fi::CanFrame tx;
  bool send = false;
  ASSERT_EQ(u.start(5, 0x6502, 0, 0, tx), fi::Result::kOk);
  EXPECT_EQ(u.start(5, 0x6502, 0, 0, tx), fi::Result::kBadValue);  // busy
  EXPECT_EQ(u.on_frame(answer({0x80, 0x02, 0x65, 0, 0, 0, 2, 6}), 1, tx, send), State::kAborted);
  EXPECT_EQ(u.abort_code(), 0x06020000u);
  EXPECT_FALSE(send);
  u.reset();
  ASSERT_EQ(u.start(5, 0x6502, 0, 100, tx), fi::Result::kOk);
  EXPECT_EQ(u.on_frame(answer({0x43, 0x02, 0x65, 0, 1, 0, 0, 0}, 6), 101, tx, send),
            State::kBusy);  // another node's answer: not ours
  EXPECT_EQ(u.on_tick(1099, tx, send), State::kBusy);
  EXPECT_EQ(u.on_tick(1100, tx, send), State::kTimedOut);
  ASSERT_TRUE(send);
  EXPECT_EQ(fi::get_u32(tx.data + 4), 0x05040000u);
  u.reset();
  ASSERT_EQ(u.start(5, 0x6502, 0, 0, tx), fi::Result::kOk);
  EXPECT_EQ(u.on_frame(answer({0x43, 0x00, 0x10, 0, 1, 0, 0, 0}), 1, tx, send),
            State::kProtocolError);  // answer for 0x1000
}

TEST(SdoUpload, TooLongIsAbortedOutOfMemory) {
  fi::SdoUpload u(1000);
  fi::CanFrame tx;
  bool send = false;
  ASSERT_EQ(u.start(5, 0x1008, 0, 0, tx), fi::Result::kOk);
  u.on_frame(answer({0x40, 0x08, 0x10, 0}), 1, tx, send);
  std::uint8_t toggle = 0;
  State st = State::kBusy;
  int segments = 0;
  while (st == State::kBusy && segments < 1000) {
    st = u.on_frame(
        answer({static_cast<std::uint8_t>(toggle << 4), 'a', 'b', 'c', 'd', 'e', 'f', 'g'}), 2, tx,
        send);
    toggle ^= 1;
    ++segments;
  }
  EXPECT_EQ(st, State::kAborted);
  EXPECT_EQ(u.abort_code(), fi::SdoUpload::kOutOfMemory);
  EXPECT_EQ(segments, 586);  // ceil(4096 / 7)
  EXPECT_EQ(u.size(), fi::SdoUpload::kMaxBytes);
  EXPECT_TRUE(u.truncated());
}
