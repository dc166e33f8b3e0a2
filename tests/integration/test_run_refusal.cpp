// A joint-limit refusal through the real binary (issue 16): `tissueq run` on
// scenes/c1-rcm.yaml with the instruments' insertion speed limited to
// 0.2 mm/s (the first action's ramp needs far more) must end in a safe stop
// with exit 3 (docs/run.md) and exactly one line on stderr naming the
// grasper and the limit; summary.json says the same. A workspace that one
// instrument cannot reach (yaw limited to +-10 deg) is refused before
// anything runs: one line naming the scene field, exit 1.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "../support/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using tissueq::test::sh;
using tissueq::test::slurp;

const std::string kSrc = TISSUEQ_SOURCE_DIR;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size(), ++n)
    s.replace(at, from.size(), to);
  EXPECT_EQ(n, 2u) << from;  // one per grasper
  return s;
}

class RunRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq-run-refusal-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // scenes/c1-rcm.yaml with `extra` added to each instrument, and a training
  // run config on it (arm sim, camera sim: no policy needed).
  std::string config(const std::string& extra) {
    std::string scene = slurp(kSrc + "/scenes/c1-rcm.yaml");
    scene = replace_all(scene, "0.048, 0.062] }", "0.048, 0.062]" + extra + " }");
    std::ofstream(dir_ / "scene.yaml") << scene;
    std::ofstream(dir_ / "run.yaml")
        << "scene: scene.yaml\n"
           "arm: { backend: sim }\n"
           "camera: { backend: sim, fps: 30 }\n"
           "policy: { mode: train, seed: 1, episodes: 1, actions: 20 }\n"
           "realtime: { lock_memory: false, period_us: 1000 }\n";
    return (dir_ / "run.yaml").string();
  }
  int run(const std::string& cfg) {
    return sh(std::string(TISSUEQ_BIN) + " run --quiet --config " + cfg + " --out " +
              (dir_ / "out").string() + " --seconds 120 >" + (dir_ / "stdout").string() + " 2>" +
              (dir_ / "stderr").string());
  }
  fs::path dir_;
};

}  // namespace

TEST_F(RunRefusal, AJointSpeedRefusalIsOneLineAndAFailSafeStop) {
  const int rc = run(config(", max_insertion_m_s: 0.0002"));
  const std::string err = slurp(dir_ / "stderr");
  EXPECT_EQ(rc, 3) << err << slurp(dir_ / "stdout");
  // Exactly one line, naming the grasper and the limit.
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_TRUE(std::regex_match(
      err, std::regex("tissueq: run: fail-safe stop: fault joint_limit: grasper [12]: "
                      "joint_speed\n")))
      << err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(j["fault"]["reason"], "joint_limit") << j["fault"].dump();
  EXPECT_NE(j["fault"]["text"].get<std::string>().find(": joint_speed"), std::string::npos);
  EXPECT_EQ(j["exit_code"], 3);
  EXPECT_TRUE(j["partial"].get<bool>());
  EXPECT_GE(j["safety"]["faults"].get<int>(), 1);
  EXPECT_TRUE(j["shutdown"]["acknowledged"].get<bool>());
}

TEST_F(RunRefusal, AWorkspaceBeyondTheYawLimitIsRefusedBeforeTheRunInOneLine) {
  const int rc = run(config(", yaw_deg: [-10, 10]"));
  const std::string err = slurp(dir_ / "stderr");
  EXPECT_EQ(rc, 1) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("yaw_limit"), std::string::npos) << err;
  EXPECT_NE(err.find("scene.yaml"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
}
