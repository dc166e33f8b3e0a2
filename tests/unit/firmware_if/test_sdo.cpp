#include <gtest/gtest.h>

#include "tissueq/firmware_if/sdo.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Result;
using fi::Sdo;
using fi::SdoCommand;

TEST(Sdo, ExpeditedDownloadBytesMatchCia301) {
  CanFrame f;
  // 2-byte write of 0x1017 = 100 ms: command 0x2B (n = 2, e = 1, s = 1).
  ASSERT_EQ(fi::encode_sdo_request(1, {SdoCommand::kDownloadRequest, 0x1017, 0, 2, 100}, f),
            Result::kOk);
  EXPECT_EQ(f.id, 0x601u);
  EXPECT_EQ(f.len, 8);
  const std::uint8_t want[8] = {0x2B, 0x17, 0x10, 0x00, 100, 0, 0, 0};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  // 1 byte: 0x2F, 4 bytes: 0x23.
  ASSERT_EQ(fi::encode_sdo_request(1, {SdoCommand::kDownloadRequest, 0x6060, 0, 1, 8}, f),
            Result::kOk);
  EXPECT_EQ(f.data[0], 0x2F);
  ASSERT_EQ(fi::encode_sdo_request(1, {SdoCommand::kDownloadRequest, 0x1600, 1, 4, 0x60400010}, f),
            Result::kOk);
  EXPECT_EQ(f.data[0], 0x23);
  EXPECT_EQ(f.data[7], 0x60);
  std::uint8_t node = 0;
  Sdo m;
  ASSERT_EQ(fi::decode_sdo_request(f, node, m), Result::kOk);
  EXPECT_EQ(node, 1);
  EXPECT_EQ(m.command, SdoCommand::kDownloadRequest);
  EXPECT_EQ(m.index, 0x1600);
  EXPECT_EQ(m.sub, 1);
  EXPECT_EQ(m.size, 4);
  EXPECT_EQ(m.value, 0x60400010u);
}

TEST(Sdo, UploadResponseAndAbort) {
  CanFrame f;
  ASSERT_EQ(fi::encode_sdo_response(3, {SdoCommand::kUploadResponse, 0x1000, 0, 4, 0x00020192}, f),
            Result::kOk);
  EXPECT_EQ(f.id, 0x583u);
  EXPECT_EQ(f.data[0], 0x43);
  std::uint8_t node = 0;
  Sdo m;
  ASSERT_EQ(fi::decode_sdo_response(f, node, m), Result::kOk);
  EXPECT_EQ(m.value, 0x00020192u);
  ASSERT_EQ(
      fi::encode_sdo_response(3, {SdoCommand::kAbort, 0x2000, 0, 0, fi::abort_code::kNoObject}, f),
      Result::kOk);
  EXPECT_EQ(f.data[0], 0x80);
  EXPECT_EQ(f.data[4], 0x00);
  EXPECT_EQ(f.data[7], 0x06);
  ASSERT_EQ(fi::decode_sdo_response(f, node, m), Result::kOk);
  EXPECT_EQ(m.command, SdoCommand::kAbort);
  EXPECT_EQ(m.value, 0x06020000u);
  ASSERT_EQ(fi::encode_sdo_response(3, {SdoCommand::kDownloadResponse, 0x1017, 0, 0, 0}, f),
            Result::kOk);
  EXPECT_EQ(f.data[0], 0x60);
}

TEST(Sdo, BadFramesDecodeToErrors) {
  CanFrame f;
  std::uint8_t node = 0;
  Sdo m;
  ASSERT_EQ(fi::encode_sdo_request(2, {SdoCommand::kUploadRequest, 0x6041, 0, 0, 0}, f),
            Result::kOk);
  EXPECT_EQ(f.data[0], 0x40);
  f.len = 7;
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kBadLength);
  f.len = 8;
  f.data[5] = 1;  // upload request data bytes are reserved
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kReservedBits);
  f.data[5] = 0;
  f.data[0] = 0x21;  // segmented download initiate (e = 0)
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kUnsupported);
  f.data[0] = 0x3B;  // bit 4 reserved
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kReservedBits);
  f.data[0] = 0x2F;  // 1-byte download, but byte 5 non-zero
  f.data[5] = 9;
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kReservedBits);
  f.data[0] = 0xE0;  // cs 7 is not defined
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kBadValue);
  f.id = 0x581;
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kWrongId);
  f.id = 0x600;  // node 0
  EXPECT_EQ(fi::decode_sdo_request(f, node, m), Result::kWrongId);
  EXPECT_EQ(fi::encode_sdo_request(1, {SdoCommand::kDownloadRequest, 0, 0, 5, 0}, f),
            Result::kBadValue);
  EXPECT_EQ(fi::encode_sdo_request(1, {SdoCommand::kUploadResponse, 0, 0, 4, 0}, f),
            Result::kBadValue);
}

TEST(Sdo, ExpeditedWithoutSizeMeansFourBytes) {
  CanFrame f;
  f.id = 0x605;
  f.len = 8;
  f.data[0] = 0x22;  // e = 1, s = 0
  f.data[4] = 0xFF;
  f.data[7] = 0xEE;
  std::uint8_t node = 0;
  Sdo m;
  ASSERT_EQ(fi::decode_sdo_request(f, node, m), Result::kOk);
  EXPECT_EQ(m.size, 4);
  EXPECT_EQ(m.value, 0xEE0000FFu);
}
