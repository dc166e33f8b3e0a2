// `tissueq bench settle` on C1 and C3 (2 x 60 actions each): every action
// with a whole settle counted, rest steps within the action's steps, the
// markers' distance to their frame position shrinking through the settle and
// fractions that are fractions. A smoke test of the measuring tool behind
// docs/simulation.md ("Training speed": why the settle is not stopped early);
// the figures themselves are in the doc, not asserted here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

TEST(BenchSettle, FiguresAreWholeAndConsistent) {
  const fs::path dir = fs::temp_directory_path() / ("tissueq_settle_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scenes = std::string(TISSUEQ_SCENES_DIR);
  const std::string cmd = std::string(TISSUEQ_BIN) + " bench settle --scene " + scenes +
                          "/c1.yaml " + scenes + "/c3.yaml --seed 1 --episodes 2 --actions 60" +
                          " --json " + (dir / "s.json").string() + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;
  std::ifstream in(dir / "s.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  fs::remove_all(dir);
  EXPECT_DOUBLE_EQ(j.at("tolerance_px").get<double>(), 0.05);
  ASSERT_EQ(j.at("scenes").size(), 2U);
  for (const auto& s : j.at("scenes")) {
    SCOPED_TRACE(s.at("scene").get<std::string>());
    // Each episode's first frame follows no action; every other one a whole one.
    EXPECT_GE(s.at("actions").get<int>(), 2 * 60 - 4);
    EXPECT_LE(s.at("actions").get<int>(), 2 * 60);
    const auto& r = s.at("rest_step");
    EXPECT_GE(r.at("p10").get<double>(), 1.0);
    EXPECT_LE(r.at("max").get<double>(), 202.0);
    EXPECT_LE(r.at("p10").get<double>(), r.at("median").get<double>());
    EXPECT_LE(r.at("median").get<double>(), r.at("max").get<double>());
    const auto& px = s.at("px_from_frame_at_step");
    EXPECT_LT(px.at("199").at("median").get<double>(), px.at("150").at("median").get<double>());
    EXPECT_LT(px.at("150").at("median").get<double>(), px.at("50").at("median").get<double>());
    for (const auto& [k, f] : s.at("fraction_rest_by").items()) {
      EXPECT_GE(f.get<double>(), 0.0) << k;
      EXPECT_LE(f.get<double>(), 1.0) << k;
    }
  }
}
