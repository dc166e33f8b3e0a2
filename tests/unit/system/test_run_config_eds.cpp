// arm.axes[].eds in the run configuration: the drive's EDS/DCF is loaded
// (relative to the config's folder) into AxisConfig::eds; a file that cannot
// be read or is no EDS is one line "file:line: arm.axes[i].eds: <the reader's
// line>"; the reader's warnings go to stderr and RunConfig::warnings.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "run_config_errors.hpp"
#include "tissueq/system/run_config.hpp"

namespace fs = std::filesystem;
using tissueq::system::parse_run_config;
using tissueq::system::RunConfigError;

using tissueq::system::testing::error_of;

namespace {

// A CAN arm config whose axis 1 (node 2) line is `axis1` (line 8 of the text).
std::string config(const std::string& axis1) {
  return "scene: s.yaml\n"
         "arm:\n"
         "  backend: can\n"
         "  iface: vcan0\n"
         "  period_us: 2000\n"
         "  axes:\n"
         "    - { node: 1 }\n"
         "    - " +
         axis1 +
         "\n"
         "    - { node: 3 }\n"
         "    - { node: 4 }\n"
         "camera: { backend: sim }\n";
}

// A fresh folder under the temporary directory, removed at the end.
struct TempDir {
  fs::path dir =
      fs::temp_directory_path() / ("tq-eds-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(dir); }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
};

}  // namespace

TEST(RunConfigEds, AGoodEdsPathFillsTheAxisFactsRelativeToTheConfig) {
  // A config in configs/ naming ../firmware_if/eds/minimal.eds.
  const std::string source = std::string(TISSUEQ_SOURCE_DIR) + "/configs/x.yaml";
  const auto c =
      parse_run_config(config("{ node: 2, eds: ../firmware_if/eds/minimal.eds }"), source);
  const auto& e = c.arm.can.axes[1].eds;
  ASSERT_TRUE(e.facts.loaded);
  EXPECT_EQ(std::string(e.file.data()),
            std::string(TISSUEQ_SOURCE_DIR) + "/firmware_if/eds/minimal.eds");
  EXPECT_EQ(e.facts.identity_subs(), 0x03);  // 0x1018 sub 0-1 only
  EXPECT_FALSE(e.facts.get(0x1016, 1).exists());
  EXPECT_TRUE(e.facts.get(0x6060, 0).writable());
  for (std::size_t a : {0u, 2u, 3u}) EXPECT_FALSE(c.arm.can.axes[a].eds.facts.loaded) << a;
  EXPECT_TRUE(c.warnings.empty());
}

TEST(RunConfigEds, AMissingFileIsOneLineNamingConfigLineFieldAndFile) {
  EXPECT_EQ(error_of(config("{ node: 2, eds: nope.eds }"), "/cfg/bad.yaml"),
            "/cfg/bad.yaml:8: arm.axes[1].eds: /cfg/nope.eds: cannot open: No such file or "
            "directory");
}

TEST(RunConfigEds, AMalformedFileIsOneLineNamingFileAndField) {
  TempDir t;
  t.write("junk.eds", "this is no electronic data sheet\njust = words\n");
  const std::string source = (t.dir / "run.yaml").string();
  const std::string e = error_of(config("{ node: 2, eds: junk.eds }"), source);
  EXPECT_EQ(
      e.rfind(source + ":8: arm.axes[1].eds: " + (t.dir / "junk.eds").string() + ": not an EDS/DCF",
              0),
      0u)
      << e;
}

TEST(RunConfigEds, WarningsOfTheReaderGoToStderrAndAreNotFatal) {
  TempDir t;
  std::ifstream full(std::string(TISSUEQ_SOURCE_DIR) + "/firmware_if/eds/full.eds");
  std::string text((std::istreambuf_iterator<char>(full)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find('\n', text.find("[1017]"));  // CiA 306: CRLF lines
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 1, "Colour=blue\r\n");
  t.write("odd.eds", text);
  ::testing::internal::CaptureStderr();
  const auto c = parse_run_config(config("{ node: 2, eds: odd.eds }"), (t.dir / "r.yaml").string());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(c.arm.can.axes[1].eds.facts.loaded);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("arm.axes[1].eds: "), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("odd.eds:"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("[1017] Colour: unknown key"), std::string::npos) << c.warnings[0];
  EXPECT_NE(err.find(c.warnings[0]), std::string::npos) << err;
}
