// Region-of-interest rendering changes nothing but the time: a short
// `tissueq train` (2 x 100 actions) with the default (only the tracker's
// search windows rendered) and with --full-frames writes byte-identical
// train.csv and the same final weights, on C1 and C4 (graspers over the
// sheet, occlusions); then `tissueq test --no-video` (no frame sink, so
// regions too) gives the same test summary both ways. The summaries'
// region_frames show the regions were really used in one run and not the
// other, so the comparison cannot pass by both runs rendering whole frames.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(TISSUEQ_BIN) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json json_of(const fs::path& p) {
  return nlohmann::json::parse(slurp(p));
}

class RoiIdentity : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_roi_" + std::to_string(::getpid()) + "_" + GetParam());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TQ_KEEP") == nullptr) fs::remove_all(dir_);
  }
  std::string scene() const { return std::string(TISSUEQ_SCENES_DIR) + "/" + GetParam() + ".yaml"; }
  fs::path dir_;
};

TEST_P(RoiIdentity, TrainAndTestAreTheSameWithWholeFrames) {
  const std::string budget = " --seed 2 --episodes 2 --actions 100 --quiet";
  ASSERT_EQ(run("train --scene " + scene() + budget + " --out " + (dir_ / "roi").string()), 0);
  ASSERT_EQ(
      run("train --scene " + scene() + budget + " --full-frames --out " + (dir_ / "full").string()),
      0);
  const std::string csv = slurp(dir_ / "roi" / "train.csv");
  EXPECT_GT(csv.size(), 1000u);
  EXPECT_TRUE(csv == slurp(dir_ / "full" / "train.csv")) << "train.csv differs";
  const auto a = json_of(dir_ / "roi" / "summary.json");
  const auto b = json_of(dir_ / "full" / "summary.json");
  EXPECT_EQ(a["weights"], b["weights"]);
  EXPECT_EQ(a["occluded"], b["occluded"]);
  EXPECT_EQ(a["frames"], b["frames"]);
  // The regions were used (all but the first frame of each episode, and any
  // frame after a lost track), and not with --full-frames.
  EXPECT_GT(a["region_frames"].get<int>(), a["frames"].get<int>() / 2);
  EXPECT_EQ(b["region_frames"].get<int>(), 0);

  for (const char* mode : {"roi", "full"}) {
    const std::string extra = std::string(mode) == "full" ? " --full-frames" : "";
    ASSERT_EQ(run("test --scene " + scene() + " --policy " +
                  (dir_ / "roi" / "policy.json").string() + " --actions 40 --no-video --quiet" +
                  extra + " --out " + (dir_ / (std::string("test_") + mode)).string()),
              0)
        << mode;
  }
  const auto ta = json_of(dir_ / "test_roi" / "summary.json");
  const auto tb = json_of(dir_ / "test_full" / "summary.json");
  for (const char* k : {"final_error_px", "success", "actions", "actions_to_success"})
    EXPECT_EQ(ta[k], tb[k]) << k;
  EXPECT_TRUE(slurp(dir_ / "test_roi" / "test.csv") == slurp(dir_ / "test_full" / "test.csv"))
      << "test.csv differs";
}

INSTANTIATE_TEST_SUITE_P(Scenes, RoiIdentity, ::testing::Values("c1", "c4"));

}  // namespace
