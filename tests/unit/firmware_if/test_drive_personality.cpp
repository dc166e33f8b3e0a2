// The drive personalities (personality.hpp): each differs from `full` where
// its traits say, and only there.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "loopback.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace fi = tissueq::firmware_if;
using fi::CanFrame;
using fi::Personality;
using fi::Result;
using fi::Sdo;
using fi::SdoCommand;

namespace {

struct One {
  fi::Drive drive;
  fi::test::Loopback bus;
  fi::Outbox boot;
  explicit One(Personality p) : drive(config(p)) {
    bus.drives = {&drive};
    drive.power_on(0, boot);
  }
  static fi::DriveConfig config(Personality p) {
    fi::DriveConfig c;
    c.personality = p;
    return c;
  }
  // One SDO round trip: 0 = done (value in `v`), else the abort code.
  std::uint32_t sdo(SdoCommand cmd, std::uint16_t i, std::uint8_t s, std::uint8_t size,
                    std::uint32_t value, std::uint32_t* v = nullptr) {
    CanFrame f;
    EXPECT_EQ(fi::encode_sdo_request(1, {cmd, i, s, size, value}, f), Result::kOk);
    bus.rx.clear();
    bus.send(f);
    EXPECT_EQ(bus.rx.size(), 1u);
    if (bus.rx.empty()) return 0xFFFFFFFFu;
    Sdo m;
    std::uint8_t node = 0;
    EXPECT_EQ(fi::decode_sdo_response(bus.rx.back(), node, m), Result::kOk);
    if (v != nullptr) *v = m.value;
    return m.command == SdoCommand::kAbort ? m.value : 0;
  }
  std::uint32_t write(std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v) {
    return sdo(SdoCommand::kDownloadRequest, i, s, size, v);
  }
  std::uint32_t read(std::uint16_t i, std::uint8_t s, std::uint32_t* v = nullptr) {
    return sdo(SdoCommand::kUploadRequest, i, s, 0, 0, v);
  }
  void nmt(fi::NmtCommand c) {
    CanFrame f;
    ASSERT_EQ(fi::encode_nmt({c, 0}, f), Result::kOk);
    bus.send(f);
  }
  // RPDO1 (controlword only matters here) then SYNC, `us` later.
  void cycle(std::uint16_t cw, std::uint64_t us) {
    CanFrame f;
    ASSERT_EQ(fi::encode_rpdo1({1, cw, drive.position()}, f), Result::kOk);
    bus.send(f);
    bus.tick(us);
    ASSERT_EQ(fi::encode_sync({}, f), Result::kOk);
    bus.send(f);
  }
};

}  // namespace

TEST(DrivePersonality, NamesParseBothWays) {
  for (int i = 0; i < static_cast<int>(Personality::kCount); ++i) {
    Personality p{};
    ASSERT_TRUE(fi::parse_personality(fi::to_string(static_cast<Personality>(i)), p));
    EXPECT_EQ(static_cast<int>(p), i);
  }
  Personality p{};
  EXPECT_FALSE(fi::parse_personality("epos4", p));
  EXPECT_FALSE(fi::parse_personality(nullptr, p));
}

TEST(DrivePersonality, MinimalHasOnlyTheMandatoryObjects) {
  One d(Personality::kMinimal);
  std::uint32_t v = 0;
  EXPECT_EQ(d.read(0x1018, 0, &v), 0u);
  EXPECT_EQ(v, 1u);
  EXPECT_EQ(d.read(0x1018, 1), 0u);
  EXPECT_EQ(d.read(0x1018, 2), fi::abort_code::kNoSubIndex);
  for (std::uint16_t i : {0x1016, 0x60C2, 0x100C, 0x100D, 0x6502, 0x6065, 0x607D, 0x1008})
    EXPECT_EQ(d.read(i, 0), fi::abort_code::kNoObject) << std::hex << i;
  EXPECT_EQ(d.read(0x1800, 5), fi::abort_code::kNoSubIndex);
  for (std::uint16_t i : {0x1000, 0x1001, 0x1017, 0x6041, 0x6061, 0x6064, 0x607A})
    EXPECT_EQ(d.read(i, 0), 0u) << std::hex << i;
}

TEST(DrivePersonality, FullIsUnchanged) {
  One d(Personality::kFull);
  std::uint32_t v = 0;
  EXPECT_EQ(d.read(0x1018, 0, &v), 0u);
  EXPECT_EQ(v, 4u);
  for (std::uint16_t i : {0x100C, 0x6502, 0x1006, 0x1008})
    EXPECT_EQ(d.read(i, 0), fi::abort_code::kNoObject) << std::hex << i;
  EXPECT_EQ(d.read(0x1800, 5), fi::abort_code::kNoSubIndex);
  EXPECT_EQ(d.read(0x1800, 1, &v), 0u);
  EXPECT_EQ(v, 0x181u);
  EXPECT_EQ(d.write(0x1600, 0, 1, 0), fi::abort_code::kDeviceState);  // valid PDO: refused
}

TEST(DrivePersonality, FixedMappingIsReadOnlyAndCarriesTheCycleInPdo3) {
  One d(Personality::kFixedMapping);
  std::uint32_t v = 0;
  EXPECT_EQ(d.write(0x1400, 1, 4, 0x80000201u), fi::abort_code::kReadOnly);
  EXPECT_EQ(d.write(0x1602, 0, 1, 0), fi::abort_code::kReadOnly);
  EXPECT_EQ(d.read(0x1602, 2, &v), 0u);
  EXPECT_EQ(v, 0x607A0020u);
  EXPECT_EQ(d.read(0x1802, 1, &v), 0u);
  EXPECT_EQ(v, 0x40000381u);                // valid, no RTR (bit 30)
  EXPECT_EQ(d.write(0x1802, 2, 1, 1), 0u);  // the type stays writable
  EXPECT_EQ(d.read(0x1A03, 2, &v), 0u);
  EXPECT_EQ(v, 0x606C0020u);
}

TEST(DrivePersonality, StrictRemapNeedsDisableAndSub0ZeroAndPreOperational) {
  One d(Personality::kStrictRemap);
  EXPECT_EQ(d.write(0x1600, 0, 1, 0), fi::abort_code::kUnsupportedAccess);  // still valid
  EXPECT_EQ(d.write(0x1400, 1, 4, 0x80000201u), 0u);
  EXPECT_EQ(d.write(0x1600, 1, 4, 0x60400010u), fi::abort_code::kUnsupportedAccess);  // sub0 2
  EXPECT_EQ(d.write(0x1600, 0, 1, 0), 0u);
  EXPECT_EQ(d.write(0x1600, 1, 4, 0x60400010u), 0u);
  EXPECT_EQ(d.write(0x1600, 0, 1, 1), 0u);
  EXPECT_EQ(d.write(0x1400, 1, 4, 0x201u), 0u);
  d.nmt(fi::NmtCommand::kStart);
  EXPECT_EQ(d.write(0x1400, 1, 4, 0x80000201u), fi::abort_code::kDeviceState);
  std::uint32_t v = 0;
  EXPECT_EQ(d.read(0x1800, 0, &v), 0u);
  EXPECT_EQ(v, 5u);  // iPOS-like: subs 0, 1, 2, 3, 5
  EXPECT_EQ(d.read(0x1800, 4), fi::abort_code::kNoSubIndex);
  EXPECT_EQ(d.read(0x1800, 5), 0u);
  EXPECT_EQ(d.read(0x100C, 0), 0u);
}

TEST(DrivePersonality, BootsInFaultAndResetsOnlyOnABit7HeldOneMs) {
  One d(Personality::kBootsInFault);
  ASSERT_EQ(d.boot.size(), 2u);  // boot-up, then the EMCY
  fi::Emcy e;
  ASSERT_EQ(fi::decode_emcy(d.boot[1], e), Result::kOk);
  EXPECT_EQ(e.code, fi::kBootFaultEmcy);
  EXPECT_EQ(d.drive.statusword(), 0x0218u);
  d.nmt(fi::NmtCommand::kStart);
  d.cycle(0x00, 1000);
  d.cycle(0x80, 1000);  // edge
  d.cycle(0x00, 500);   // released after 0.5 ms: missed
  EXPECT_EQ(d.drive.state(), fi::DriveState::kFault);
  d.cycle(0x80, 1000);  // edge
  d.cycle(0x80, 900);   // held 0.9 ms: not yet
  EXPECT_EQ(d.drive.state(), fi::DriveState::kFault);
  d.cycle(0x80, 100);  // held 1.0 ms: reset
  EXPECT_EQ(d.drive.state(), fi::DriveState::kSwitchOnDisabled);
}

TEST(DrivePersonality, NoCspRefusesModeEightAndSaysSoIn6502) {
  One d(Personality::kNoCsp);
  std::uint32_t v = 0;
  EXPECT_EQ(d.read(0x6502, 0, &v), 0u);
  EXPECT_EQ(v & 0x80u, 0u);
  EXPECT_EQ(d.write(0x6060, 0, 1, 8), fi::abort_code::kValueRange);
  EXPECT_EQ(d.write(0x6060, 0, 1, 7), 0u);  // interpolated position: accepted
  One c(Personality::kBootsInFault);
  EXPECT_EQ(c.read(0x6502, 0, &v), 0u);
  EXPECT_NE(v & 0x80u, 0u);
}

TEST(DrivePersonality, WriteOnlyModeAndBootHeartbeat) {
  One w(Personality::kWriteOnlyMode);
  EXPECT_EQ(w.write(0x6060, 0, 1, 8), 0u);
  EXPECT_EQ(w.read(0x6060, 0), fi::abort_code::kWriteOnly);
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(0x6061, 0, &v), 0u);
  EXPECT_EQ(v, 8u);
  One h(Personality::kHeartbeatAtBoot);
  EXPECT_EQ(h.read(0x1017, 0, &v), 0u);
  EXPECT_EQ(v, 100u);
  h.bus.rx.clear();
  h.bus.tick(100000);
  ASSERT_EQ(h.bus.rx.size(), 1u);
  EXPECT_EQ(h.bus.rx[0].id, 0x701u);
  EXPECT_EQ(h.read(0x1018, 4), fi::abort_code::kNoSubIndex);
}

TEST(DrivePersonality, MsPeriodKeepsItsUnitAndFaultsOnASyncPeriodMismatch) {
  One d(Personality::kMsPeriod);
  EXPECT_EQ(d.write(0x60C2, 2, 1, static_cast<std::uint8_t>(-5)), fi::abort_code::kReadOnly);
  EXPECT_EQ(d.write(0x60C2, 1, 1, 200), fi::abort_code::kValueTooHigh);
  EXPECT_EQ(d.write(0x60C2, 1, 1, 2), 0u);
  EXPECT_EQ(d.write(0x1006, 0, 4, 1000), 0u);  // 1 ms announced, 2 ms interpolated
  EXPECT_EQ(d.write(0x6060, 0, 1, 8), 0u);
  d.nmt(fi::NmtCommand::kStart);
  for (std::uint16_t cw : {0x06, 0x07, 0x0F}) d.cycle(cw, 2000);
  EXPECT_EQ(d.drive.state(), fi::DriveState::kFault);
  bool emcy = false;
  for (const CanFrame& f : d.bus.rx) {
    fi::Emcy e;
    if (fi::decode_emcy(f, e) == Result::kOk && e.code == 0x8100) emcy = true;
  }
  EXPECT_TRUE(emcy);
}

TEST(DrivePersonality, DeviceNameNeedsASegmentedUpload) {
  One d(Personality::kBootsInFault);
  auto request = [&](std::uint8_t b0, std::uint16_t index) {
    CanFrame f;
    f.id = 0x601;
    f.len = 8;
    f.data[0] = b0;
    fi::put_u16(f.data + 1, index);
    d.bus.rx.clear();
    d.bus.send(f);
    EXPECT_EQ(d.bus.rx.size(), 1u);
    return d.bus.rx.empty() ? CanFrame{} : d.bus.rx[0];
  };
  CanFrame r = request(0x40, 0x1008);
  ASSERT_EQ(r.data[0], 0x41);  // segmented, size indicated
  const std::uint32_t size = fi::get_u32(r.data + 4);
  ASSERT_EQ(size, std::strlen(fi::kDeviceName));
  std::string name;
  for (std::uint8_t t = 0; name.size() < size; t ^= 1) {
    r = request(static_cast<std::uint8_t>(0x60 | (t << 4)), 0);
    ASSERT_EQ((r.data[0] >> 5), 0);
    ASSERT_EQ((r.data[0] >> 4) & 1, t);
    const int n = 7 - ((r.data[0] >> 1) & 7);
    name.append(reinterpret_cast<const char*>(r.data + 1), static_cast<std::size_t>(n));
    if (r.data[0] & 1) break;
  }
  EXPECT_EQ(name, fi::kDeviceName);
  r = request(0x70, 0);  // a segment without an upload: abort
  EXPECT_EQ(r.data[0], 0x80);
  EXPECT_EQ(fi::get_u32(r.data + 4), fi::abort_code::kCommandSpecifier);
}
