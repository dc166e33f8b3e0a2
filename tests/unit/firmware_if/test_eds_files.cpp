// The personality EDS files in firmware_if/eds/: each parses without a
// warning and its DriveFacts say what the personality is; every file matches
// the dictionary of firmware_if::Drive built with that personality object by
// object (access, size, PDO mapping, value), so the files cannot drift from
// the emulator.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <string>

#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/eds.hpp"
#include "tissueq/firmware_if/personality.hpp"

namespace fi = tissueq::firmware_if;
namespace eds = fi::eds;

namespace {

eds::Eds load(const std::string& name, std::uint8_t node = 1) {
  const eds::EdsLoad r =
      eds::load_eds(std::string(TISSUEQ_SOURCE_DIR) + "/firmware_if/eds/" + name + ".eds", node);
  EXPECT_TRUE(r.ok) << r.error;
  std::string w;
  for (const eds::Warning& x : r.eds.warnings) w += eds::format_warning(r.eds, x) + "\n";
  EXPECT_TRUE(r.eds.warnings.empty()) << name << ":\n" << w;
  return r.eds;
}

fi::DriveFacts facts(const std::string& name, std::uint8_t node = 1) {
  return eds::make_drive_facts(load(name, node));
}

// What every personality shares: identity in [DeviceInfo], a 402 servo drive.
void common(const fi::DriveFacts& f) {
  EXPECT_TRUE(f.loaded);
  EXPECT_EQ(f.get(0x1000, 0).value, 0x00020192u);
  EXPECT_EQ(f.product_number, 0x54510402u);
  EXPECT_EQ(f.revision_number, 0x00010000u);
  EXPECT_TRUE(f.has_vendor_number);
  EXPECT_EQ(f.nr_rxpdo, 4);
  EXPECT_EQ(f.nr_txpdo, 4);
  EXPECT_TRUE(f.simple_boot_up_slave);
  EXPECT_EQ(f.granularity, 8);
  for (std::uint16_t i : {0x6040, 0x6060, 0x607A}) EXPECT_TRUE(f.get(i, 0).writable()) << i;
  for (std::uint16_t i : {0x6041, 0x6061, 0x6064}) EXPECT_TRUE(f.get(i, 0).readable()) << i;
  EXPECT_TRUE(f.get(0x1017, 0).writable());
}

bool is_access(fi::EdsAccess e, fi::Access a) {
  switch (a) {
    case fi::Access::kReadOnly:
      return e == fi::EdsAccess::kRo || e == fi::EdsAccess::kConst;
    case fi::Access::kWriteOnly:
      return e == fi::EdsAccess::kWo;
    case fi::Access::kReadWrite:
      return e == fi::EdsAccess::kRw || e == fi::EdsAccess::kRww || e == fi::EdsAccess::kRwr;
  }
  return false;
}

// Every entry of `e` is in the drive's dictionary with the same access, size,
// PDO mapping flag and (where the EDS gives one) value, and nothing the drive
// has is missing.
// 0x1008 is served by segmented upload outside the dictionary; 0x1001 and the
// statusword are live values.
void expect_matches_drive(const eds::Eds& e, const fi::Drive& d) {
  std::size_t matched = 0;
  for (const auto& [key, en] : e.entries) {
    if (en.index == 0x1008) continue;
    const fi::OdEntry* od = d.od().find(en.index, en.sub);
    ASSERT_NE(od, nullptr) << e.source << " " << std::hex << en.index << ":" << int(en.sub);
    ++matched;
    EXPECT_TRUE(is_access(en.access, od->access)) << std::hex << en.index << ":" << int(en.sub);
    EXPECT_EQ(fi::data_type_bytes(en.data_type) * 8, od->bits)
        << std::hex << en.index << ":" << int(en.sub);
    EXPECT_EQ(en.pdo_mapping, od->mappable != fi::Mappable::kNo)
        << e.source << " " << std::hex << en.index << ":" << int(en.sub);
    if (en.index == 0x1001) continue;
    if (!en.default_value) {  // only the statusword: its value is the drive's state
      EXPECT_EQ(en.index, 0x6041);
      continue;
    }
    const auto bits = od->bits == 32 ? 0xFFFFFFFFu : ((1u << od->bits) - 1u);
    EXPECT_EQ(static_cast<std::uint32_t>(*en.default_value) & bits, od->value)
        << e.source << " " << std::hex << en.index << ":" << int(en.sub);
  }
  EXPECT_EQ(matched, d.od().size()) << e.source;  // nothing the drive has is missing
}

}  // namespace

// Every personality the emulator has (kCount of them: a new one without a
// file fails here), its file against its Drive, at two node ids ($NODEID).
TEST(EdsFiles, EveryPersonalityDescribesTheEmulatorsDrive) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(fi::Personality::kCount); ++i) {
    const auto p = static_cast<fi::Personality>(i);
    for (std::uint8_t node : {1, 3}) {
      SCOPED_TRACE(std::string(fi::to_string(p)) + " node " + std::to_string(node));
      fi::DriveConfig cfg;
      cfg.node = node;
      cfg.personality = p;
      fi::Drive d{cfg};
      fi::Outbox o;
      d.power_on(0, o);
      expect_matches_drive(load(fi::to_string(p), node), d);
    }
  }
}

// The comparison can fail: a file one object off the emulator is caught.
TEST(EdsFiles, TheComparisonCatchesAFileOffTheEmulator) {
  fi::DriveConfig cfg;
  cfg.node = 1;
  cfg.personality = fi::Personality::kHeartbeatAtBoot;
  fi::Drive d{cfg};
  fi::Outbox o;
  d.power_on(0, o);
  const eds::Eds full = load("full", 1);  // 0x1017 = 0 and 0x1018:4: not this drive
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter r(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    expect_matches_drive(full, d);
  }
  EXPECT_GT(failures.size(), 0);
}

TEST(EdsFiles, Full) {
  const fi::DriveFacts f = facts("full");
  common(f);
  EXPECT_EQ(f.identity_subs(), 0x1F);
  EXPECT_TRUE(f.get(0x1016, 1).writable());
  EXPECT_TRUE(f.get(0x60C2, 1).writable() && f.get(0x60C2, 2).writable());
  EXPECT_EQ(static_cast<std::int8_t>(f.get(0x60C2, 2).value), -3);
  EXPECT_FALSE(f.get(0x1800, 5).exists());
  EXPECT_FALSE(f.get(0x100C, 0).exists());
  EXPECT_FALSE(f.get(0x6502, 0).exists());
  EXPECT_EQ(f.csp(), fi::CspSupport::kUnknown);
  for (int n = 1; n <= 4; ++n) EXPECT_FALSE(f.mapping_fixed(true, n) || f.mapping_fixed(false, n));
  EXPECT_EQ(f.get(0x1400, 1).value, 0x201u);
  EXPECT_EQ(f.get(0x1801, 1).value, 0x80000281u);
  std::uint32_t m[8] = {};
  ASSERT_EQ(f.declared_mapping(true, 1, m), 2u);
  EXPECT_EQ(m[0], 0x60400010u);
  EXPECT_EQ(m[1], 0x607A0020u);
  EXPECT_TRUE(check_write(f, 0x1600, 1, 4).allowed);
  EXPECT_TRUE(check_write(f, 0x6060, 0, 1).allowed);
}

TEST(EdsFiles, Minimal) {
  const fi::DriveFacts f = facts("minimal");
  common(f);
  EXPECT_EQ(f.identity_subs(), 0x03);  // 0x1018 sub 0 and 1 only
  EXPECT_EQ(f.get(0x1018, 0).value, 1u);
  for (std::uint16_t i : {0x1016, 0x100C, 0x100D, 0x60C2, 0x6065, 0x607D, 0x6080, 0x60C5, 0x6502})
    EXPECT_FALSE(f.get(i, i == 0x607D || i == 0x60C2 || i == 0x1016 ? 1 : 0).exists()) << i;
  EXPECT_FALSE(f.get(0x1800, 5).exists());
  EXPECT_STREQ(check_write(f, 0x1016, 1, 4).reason, "0x1016:1 is not in the EDS");
  EXPECT_FALSE(check_write(f, 0x60C2, 1, 1).allowed);
  EXPECT_TRUE(check_write(f, 0x1A00, 1, 4).allowed);
}

TEST(EdsFiles, FixedMapping) {
  const fi::DriveFacts f = facts("fixed-mapping", 2);
  common(f);
  for (int n = 1; n <= 4; ++n) {
    EXPECT_TRUE(f.mapping_fixed(true, n)) << n;
    EXPECT_TRUE(f.mapping_fixed(false, n)) << n;
    EXPECT_FALSE(f.get(static_cast<std::uint16_t>(0x1400 + n - 1), 1).writable());
    EXPECT_FALSE(f.get(static_cast<std::uint16_t>(0x1800 + n - 1), 1).writable());
    EXPECT_TRUE(f.get(static_cast<std::uint16_t>(0x1800 + n - 1), 2).writable());  // type
  }
  std::uint32_t m[8] = {};
  ASSERT_EQ(f.declared_mapping(true, 3, m), 2u);  // RPDO3 = 6040 + 607A
  EXPECT_EQ(m[0], 0x60400010u);
  EXPECT_EQ(m[1], 0x607A0020u);
  ASSERT_EQ(f.declared_mapping(false, 3, m), 2u);  // TPDO3 = 6041 + 6064
  EXPECT_EQ(m[0], 0x60410010u);
  EXPECT_EQ(m[1], 0x60640020u);
  ASSERT_EQ(f.declared_mapping(true, 1, m), 1u);   // RPDO1 = 6040 only
  EXPECT_EQ(f.get(0x1402, 1).value, 0x402u);       // RPDO3 valid
  EXPECT_EQ(f.get(0x1401, 1).value, 0x80000302u);  // RPDO2 disabled
  EXPECT_EQ(f.get(0x1802, 1).value, 0x40000382u);  // TPDO3 valid, no RTR (bit 30)
  EXPECT_STREQ(check_write(f, 0x1A02, 1, 4).reason, "0x1A02:1 is const in the EDS");
  EXPECT_STREQ(check_write(f, 0x1400, 1, 4).reason, "0x1400:1 is read-only (ro) in the EDS");
}

TEST(EdsFiles, StrictRemap) {
  const fi::DriveFacts f = facts("strict-remap");
  common(f);
  EXPECT_TRUE(f.get(0x100C, 0).writable() && f.get(0x100D, 0).writable());
  for (std::uint16_t p = 0; p < 4; ++p) {
    EXPECT_EQ(f.get(0x1800 + p, 0).value, 5u);
    EXPECT_TRUE(f.get(0x1800 + p, 3).writable());
    EXPECT_FALSE(f.get(0x1800 + p, 4).exists());
    EXPECT_EQ(f.get(0x1800 + p, 5).value, 100u);  // event timer, ms
  }
  EXPECT_FALSE(f.mapping_fixed(true, 1));
}

TEST(EdsFiles, BootsInFault) {
  const fi::DriveFacts f = facts("boots-in-fault");
  common(f);
  EXPECT_EQ(f.csp(), fi::CspSupport::kYes);
  EXPECT_EQ(f.get(0x6502, 0).value, 0xE5u);
  EXPECT_TRUE(f.get(0x1008, 0).readable());
  EXPECT_EQ(f.get(0x1008, 0).data_type, 0x0009);  // VISIBLE_STRING
}

TEST(EdsFiles, NoCsp) {
  const fi::DriveFacts f = facts("no-csp");
  common(f);
  EXPECT_EQ(f.csp(), fi::CspSupport::kNo);
  EXPECT_EQ(f.get(0x6502, 0).value, 0x65u);
}

TEST(EdsFiles, HeartbeatAtBoot) {
  const fi::DriveFacts f = facts("heartbeat-at-boot");
  common(f);
  EXPECT_EQ(f.get(0x1017, 0).value, 100u);  // heartbeats at power-on, before any master
  EXPECT_EQ(f.identity_subs(), 0x0F);       // 0x1018 sub 0-3: no serial number
  EXPECT_EQ(f.get(0x1018, 0).value, 3u);
  EXPECT_FALSE(f.get(0x1018, 4).exists());
  EXPECT_TRUE(f.get(0x1016, 1).writable());
  EXPECT_TRUE(f.get(0x60C2, 1).writable() && f.get(0x60C2, 2).writable());
  EXPECT_EQ(f.csp(), fi::CspSupport::kUnknown);
  EXPECT_FALSE(f.mapping_fixed(true, 1) || f.mapping_fixed(false, 1));
}

TEST(EdsFiles, WriteOnlyMode) {
  const fi::DriveFacts f = facts("write-only-mode");
  common(f);
  EXPECT_EQ(f.get(0x6060, 0).access, fi::EdsAccess::kWo);
  EXPECT_FALSE(f.get(0x6060, 0).readable());
  EXPECT_TRUE(check_write(f, 0x6060, 0, 1).allowed);  // mode 8 can still be set
  EXPECT_TRUE(f.get(0x6061, 0).readable());           // and read back from the display
  for (std::uint8_t s = 0; s <= 2; ++s) EXPECT_FALSE(f.get(0x60C2, s).exists()) << int(s);
  EXPECT_EQ(f.identity_subs(), 0x03);  // 0x1018 sub 0-1 only
  EXPECT_TRUE(f.get(0x1016, 1).writable());
  EXPECT_TRUE(f.get(0x6065, 0).writable());
}

TEST(EdsFiles, MsPeriod) {
  const fi::DriveFacts f = facts("ms-period", 2);
  common(f);
  EXPECT_EQ(static_cast<std::int8_t>(f.get(0x60C2, 2).value), -3);  // ms, fixed
  EXPECT_FALSE(f.get(0x60C2, 2).writable());
  EXPECT_STREQ(check_write(f, 0x60C2, 2, 1).reason, "0x60C2:2 is read-only (ro) in the EDS");
  EXPECT_TRUE(check_write(f, 0x60C2, 1, 1).allowed);
  EXPECT_TRUE(f.get(0x1006, 0).writable());  // the SYNC period the drive checks
  EXPECT_EQ(f.get(0x1006, 0).data_type, 0x0007);
  EXPECT_EQ(f.get(0x1800, 1).value, 0x40000182u);  // TPDO1 valid, no RTR (bit 30)
  EXPECT_EQ(f.get(0x1801, 1).value, 0xC0000282u);  // TPDO2 disabled, no RTR
  EXPECT_EQ(f.get(0x1400, 1).value, 0x202u);
  EXPECT_EQ(f.identity_subs(), 0x1F);
  EXPECT_FALSE(f.mapping_fixed(false, 1));
}
