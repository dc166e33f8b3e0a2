// The EDS/DCF reader (firmware_if_eds) on small texts written here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tissueq/firmware_if/eds.hpp"

namespace eds = tissueq::firmware_if::eds;
using tissueq::firmware_if::CspSupport;
using tissueq::firmware_if::EdsAccess;

namespace {

// A small but complete EDS: a VAR, a RECORD with subs, a node-relative COB-ID.
const char* kSmall = R"([FileInfo]
FileName=small.eds
EDSVersion=4.0

[DeviceInfo]
VendorName=Test
VendorNumber=0x0000ABCD
ProductNumber=1234
RevisionNumber=010
Granularity=8
NrOfRXPDO=1
NrOfTXPDO=1
SimpleBootUpSlave=1

[MandatoryObjects]
SupportedObjects=2
1=0x1000
2=0x1018

[OptionalObjects]
SupportedObjects=2
1=0x1800
2=0x6502

[1000]
ParameterName=Device type
ObjectType=0x7
DataType=0x0007
AccessType=ro
DefaultValue=0x00020192
PDOMapping=0

[1018]
ParameterName=Identity
ObjectType=0x9
SubNumber=2

[1018sub0]
ParameterName=Highest sub-index
DataType=0x0005
AccessType=ro
DefaultValue=1

[1018sub1]
ParameterName=Vendor-ID
DataType=0x0007
AccessType=RO
DefaultValue=0xABCD

[1800]
ParameterName=TPDO1 communication
ObjectType=9
SubNumber=2

[1800sub0]
DataType=0x0005
AccessType=const
DefaultValue=5

[1800sub1]
ParameterName=COB-ID
DataType=0x0007
AccessType=rw
DefaultValue=$NODEID+0x180
LowLimit=0x181
HighLimit=0xFFFFFFFF

[6502]
ParameterName=Supported drive modes
DataType=0x0007
AccessType=ro
DefaultValue=0x000000A5
PDOMapping=1
)";

eds::EdsLoad parse(const std::string& text, std::uint8_t node = 0) {
  return eds::parse_eds(text, "t.eds", node);
}

bool has_warning(const eds::Eds& e, const std::string& part, int line = -1) {
  for (const eds::Warning& w : e.warnings)
    if (eds::format_warning(e, w).find(part) != std::string::npos && (line < 0 || w.line == line))
      return true;
  return false;
}

std::string all_warnings(const eds::Eds& e) {
  std::string s;
  for (const eds::Warning& w : e.warnings) s += eds::format_warning(e, w) + "\n";
  return s;
}

}  // namespace

TEST(EdsNumber, DecimalHexOctalAndNodeId) {
  std::int64_t v = 0;
  bool node = false;
  EXPECT_TRUE(eds::parse_number("1000", 0, v, node) && v == 1000 && !node);
  EXPECT_TRUE(eds::parse_number(" 0x1A00 ", 0, v, node) && v == 0x1A00);
  EXPECT_TRUE(eds::parse_number("0X1a", 0, v, node) && v == 0x1A);
  EXPECT_TRUE(eds::parse_number("017", 0, v, node) && v == 15);
  EXPECT_TRUE(eds::parse_number("0", 0, v, node) && v == 0);
  EXPECT_TRUE(eds::parse_number("-3", 0, v, node) && v == -3);
  EXPECT_TRUE(eds::parse_number("$NODEID+0x180", 5, v, node) && v == 0x185 && node);
  EXPECT_TRUE(eds::parse_number("0x200+$NodeId", 3, v, node) && v == 0x203 && node);
  EXPECT_TRUE(eds::parse_number("$NODEID", 7, v, node) && v == 7 && node);
  EXPECT_TRUE(eds::parse_number("0xFFFFFFFFFFFFFFFF", 0, v, node) && v == -1);
  v = 42;
  for (const char* bad : {"", "0x", "08", "12a", "0x1G", "$NODEID-1", "1+$NODEID+2", "--1",
                          "0x10000000000000000", "abc"}) {
    EXPECT_FALSE(eds::parse_number(bad, 1, v, node)) << bad;
    EXPECT_EQ(v, 42) << bad;
  }
}

TEST(EdsParse, ReadsObjectsDeviceInfoAndLists) {
  const eds::EdsLoad r = parse(kSmall);
  ASSERT_TRUE(r.ok) << r.error;
  const eds::Eds& e = r.eds;
  EXPECT_TRUE(e.warnings.empty()) << all_warnings(e);
  EXPECT_EQ(e.file_info.file_name, "small.eds");
  EXPECT_EQ(e.device_info.vendor_number.value(), 0xABCDu);
  EXPECT_EQ(e.device_info.product_number.value(), 1234u);
  EXPECT_EQ(e.device_info.revision_number.value(), 8u);  // octal 010
  EXPECT_TRUE(e.device_info.simple_boot_up_slave);
  EXPECT_EQ(e.mandatory, (std::vector<std::uint16_t>{0x1000, 0x1018}));
  EXPECT_EQ(e.optional, (std::vector<std::uint16_t>{0x1800, 0x6502}));
  ASSERT_NE(e.find(0x1000, 0), nullptr);
  EXPECT_EQ(e.find(0x1000, 0)->parameter_name, "Device type");
  EXPECT_EQ(e.value(0x1000, 0).value(), 0x00020192);
  EXPECT_EQ(e.find(0x1018, 1)->access, EdsAccess::kRo);  // "RO": not case-sensitive
  EXPECT_EQ(e.find(0x1800, 0)->access, EdsAccess::kConst);
  EXPECT_EQ(e.find(0x1018, 2), nullptr);
  EXPECT_TRUE(e.has_index(0x1018));
  EXPECT_FALSE(e.has_index(0x1016));
  EXPECT_EQ(e.objects.at(0x1018).sub_number, 2);
  const eds::Entry* cob = e.find(0x1800, 1);
  ASSERT_NE(cob, nullptr);
  EXPECT_TRUE(cob->node_relative);  // no node id known: the offset alone
  EXPECT_EQ(cob->default_value.value(), 0x180);
  EXPECT_EQ(cob->low_limit.value(), 0x181);
  EXPECT_TRUE(e.find(0x6502, 0)->pdo_mapping);
}

TEST(EdsParse, NodeIdResolvesAndDcfOverrides) {
  const eds::EdsLoad r = parse(kSmall, 3);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.eds.value(0x1800, 1).value(), 0x183);
  EXPECT_FALSE(r.eds.find(0x1800, 1)->node_relative);
  std::string dcf = kSmall;
  dcf += "\n[DeviceComissioning]\nNodeID=0x0A\nNodeName=axis\nBaudrate=1000\n";
  dcf.replace(dcf.find("DefaultValue=0x000000A5"), 23,
              "DefaultValue=0x000000A5\nParameterValue=0x25");
  const eds::EdsLoad d = parse(dcf, 3);
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_TRUE(d.eds.dcf);
  EXPECT_EQ(d.eds.node_id, 10);  // the DCF's own NodeID wins over the argument
  EXPECT_EQ(d.eds.value(0x1800, 1).value(), 0x18A);
  EXPECT_EQ(d.eds.value(0x6502, 0).value(), 0x25);  // ParameterValue over DefaultValue
  const auto facts = eds::make_drive_facts(d.eds);
  EXPECT_EQ(facts.node_id, 10);
  EXPECT_EQ(facts.csp(), CspSupport::kNo);
}

TEST(EdsParse, OddEntriesAreWarningsWithLines) {
  std::string t = kSmall;
  t += "Colour=blue\n";                                 // line 74: an unknown key in [6502]
  t += "[Vendor]\nX=1\n";                               // unknown section
  t += "[2000sub1]\nDataType=0x0005\nAccessType=rw\n";  // sub without its object
  t += "[6060]\nDataType=0x0002\nAccessType=maybe\nDefaultValue=eight\n";
  t += "this line is no ini line\n";
  t += "[1001]\nDataType=0x0005\nAccessType=ro\nDefaultValue=0x" + std::string(300, '0') + "\n";
  const eds::EdsLoad r = parse(t);
  ASSERT_TRUE(r.ok) << r.error;
  const eds::Eds& e = r.eds;
  EXPECT_TRUE(has_warning(e, "t.eds:74: [6502] Colour: unknown key", 74)) << all_warnings(e);
  EXPECT_TRUE(has_warning(e, "[Vendor]: section not read")) << all_warnings(e);
  EXPECT_TRUE(has_warning(e, "[2000sub1]: sub-index section without an ARRAY/RECORD object"));
  EXPECT_TRUE(has_warning(e, "[6060] AccessType: AccessType 'maybe' is not ro"));
  EXPECT_TRUE(has_warning(e, "[6060] DefaultValue: 'eight' is not a number"));
  EXPECT_TRUE(has_warning(e, "not a [section], key=value or comment line"));
  EXPECT_TRUE(has_warning(e, "line longer than 199 characters"));
  EXPECT_TRUE(has_warning(e, "[6060]: object not in [MandatoryObjects]"));
  // Still usable: the bad entry exists, with no value and (careful) ro access.
  const auto f = eds::make_drive_facts(e);
  EXPECT_TRUE(f.get(0x6060, 0).exists());
  EXPECT_FALSE(f.get(0x6060, 0).writable());
  EXPECT_FALSE(f.get(0x6060, 0).has_value);
  EXPECT_EQ(f.warnings, e.warnings.size());
}

TEST(EdsParse, ListAndSubNumberMismatchesAreWarnings) {
  std::string t = kSmall;
  t.replace(t.find("SubNumber=2"), 11, "SubNumber=5");
  t.replace(t.find("2=0x6502"), 8, "2=0x6502\n3=0x1016");
  const eds::EdsLoad r = parse(t);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(has_warning(r.eds, "[1018] SubNumber: SubNumber=5 but 2 sub-index sections"))
      << all_warnings(r.eds);
  EXPECT_TRUE(has_warning(r.eds, "entry number 1..SupportedObjects")) << all_warnings(r.eds);
}

TEST(EdsParse, CompactSubObjExpands) {
  const std::string t = std::string(kSmall) +
                        "[1016]\nObjectType=8\nCompactSubObj=3\nDataType=0x0007\n"
                        "AccessType=rw\nDefaultValue=0\n";
  const eds::EdsLoad r = parse(t);
  ASSERT_TRUE(r.ok);
  ASSERT_NE(r.eds.find(0x1016, 3), nullptr);
  EXPECT_EQ(r.eds.find(0x1016, 3)->access, EdsAccess::kRw);
  EXPECT_EQ(r.eds.value(0x1016, 0).value(), 3);
  EXPECT_EQ(r.eds.find(0x1016, 4), nullptr);
}

TEST(EdsParse, FilesThatAreNoEdsAreErrorsNamingTheFile) {
  const eds::EdsLoad a = parse("[FileInfo]\nFileName=x\n");
  EXPECT_FALSE(a.ok);
  EXPECT_EQ(a.error, "t.eds: not an EDS/DCF: no [DeviceInfo] section");
  const eds::EdsLoad b = parse("[DeviceInfo]\nVendorNumber=1\n");
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.error.find("t.eds: not an EDS/DCF: no object sections"), std::string::npos);
  const eds::EdsLoad c = eds::load_eds("/nonexistent/dir/drive.eds");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.error, "/nonexistent/dir/drive.eds: cannot open: No such file or directory");
}

TEST(EdsParse, FileOverTheCapIsAnError) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path big = dir / ("tq-eds-big-" + std::to_string(::getpid()) + ".eds");
  const std::filesystem::path ok = dir / ("tq-eds-ok-" + std::to_string(::getpid()) + ".eds");
  {
    std::ofstream f(big, std::ios::binary);
    f << kSmall;
    f.seekp(static_cast<std::streamoff>(eds::kMaxFileBytes));
    f << '\n';  // one byte past the cap
    std::ofstream g(ok, std::ios::binary);
    g << kSmall;
  }
  const eds::EdsLoad r = eds::load_eds(big.string());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, big.string() + ": 4194305 bytes, over the 4194304-byte cap of an EDS/DCF");
  // A device has no size and may never end: read to one byte past the cap.
  const eds::EdsLoad z = eds::load_eds("/dev/zero");
  EXPECT_FALSE(z.ok);
  EXPECT_EQ(z.error, "/dev/zero: over the 4194304-byte cap of an EDS/DCF (a device or pipe?)");
  const eds::EdsLoad s = eds::load_eds(ok.string(), 2);
  EXPECT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.eds.value(0x1800, 1).value(), 0x182);
  std::filesystem::remove(big);
  std::filesystem::remove(ok);
  const eds::EdsLoad d = eds::load_eds(dir.string());  // a folder
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.error.rfind(dir.string() + ": ", 0), 0u) << d.error;
}

TEST(DriveFacts, DigestAndWriteChecks) {
  const eds::EdsLoad r = parse(kSmall, 1);
  ASSERT_TRUE(r.ok);
  const auto f = eds::make_drive_facts(r.eds);
  EXPECT_TRUE(f.loaded);
  EXPECT_EQ(f.vendor_number, 0xABCDu);
  EXPECT_TRUE(f.has_vendor_number);
  EXPECT_EQ(f.identity_subs(), 0x03);    // subs 0 and 1
  EXPECT_EQ(f.csp(), CspSupport::kYes);  // 0xA5 has bit 7
  EXPECT_TRUE(f.get(0x1800, 1).writable());
  EXPECT_EQ(f.get(0x1800, 1).value, 0x181u);
  EXPECT_FALSE(f.get(0x1016, 1).exists());
  auto w = check_write(f, 0x1800, 1, 4);
  EXPECT_TRUE(w.allowed);
  EXPECT_STREQ(w.reason, "0x1800:1 is rw in the EDS");
  w = check_write(f, 0x1800, 1, 2);
  EXPECT_FALSE(w.allowed);
  EXPECT_STREQ(w.reason, "0x1800:1 is 4 bytes in the EDS, not 2");
  w = check_write(f, 0x1800, 0, 1);
  EXPECT_FALSE(w.allowed);
  EXPECT_STREQ(w.reason, "0x1800:0 is const in the EDS");
  w = check_write(f, 0x1018, 1);
  EXPECT_STREQ(w.reason, "0x1018:1 is read-only (ro) in the EDS");
  w = check_write(f, 0x1016, 1, 4);
  EXPECT_STREQ(w.reason, "0x1016:1 is not in the EDS");
  w = check_write(f, 0x2000, 1, 4);
  EXPECT_STREQ(w.reason, "0x2000:1 is not in the DriveFacts watch list");
  EXPECT_STREQ(r.eds.check_write(0x1018, 1).reason, "0x1018:1 is read-only (ro) in the EDS");
  // No 0x6502 value: unknown, only the drive can tell.
  std::string t = kSmall;
  t.replace(t.find("DefaultValue=0x000000A5"), 23, "DefaultValue=");
  EXPECT_EQ(eds::make_drive_facts(parse(t).eds).csp(), CspSupport::kUnknown);
  EXPECT_EQ(tissueq::firmware_if::DriveFacts{}.csp(), CspSupport::kUnknown);
}
