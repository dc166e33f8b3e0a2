// `tissueq track` end to end on a PNG folder: CSV rows, overlay frames,
// occluded frames flagged, and its errors (exit codes and one-line messages).
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tissueq/vision/synthetic_frames.hpp"

namespace fs = std::filesystem;
using namespace tissueq::vision;

namespace {

struct CommandResult {
  int code = -1;
  std::string err;
};

CommandResult run_tissueq(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(TISSUEQ_BIN) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  CommandResult r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  return r;
}

std::string scene_text() {
  std::ifstream f(std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream ss(row);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

struct Workdir {
  fs::path path = fs::temp_directory_path() / ("tq_track_" + std::to_string(getpid()));
  Workdir() { fs::create_directories(path / "frames"); }
  ~Workdir() {
    if (std::getenv("TQ_KEEP")) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

TEST(TrackCommand, WritesCsvOverlaysAndFlagsTheOccludedFrames) {
  Workdir w;
  cv::Mat rgb, bgr;
  for (int k = 0; k < 30; ++k) {
    SyntheticFrame f;
    f.ttp[0] = {200.5 + k, 200.25, 8};
    f.ttp[1] = {420.75, 300.5 - k, 9};
    if (k >= 10 && k < 15) f.bars.push_back({200.5 + k, 200.25, 200, 16, 90});  // hides TTP 1
    draw_synthetic(f, rgb);
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    char name[32];
    std::snprintf(name, sizeof name, "img_%d.png", k);
    ASSERT_TRUE(cv::imwrite((w.path / "frames" / name).string(), bgr));
  }
  const CommandResult r = run_tissueq(
      "track --input " + (w.path / "frames").string() + " --out " + (w.path / "out").string(),
      w.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto csv = lines(w.path / "out" / "track.csv");
  ASSERT_EQ(csv.size(), 31u);
  EXPECT_EQ(
      csv[0].rfind("frame,ttp1_u,ttp1_v,ttp1_valid,ttp1_why,ttp2_u,ttp2_v,ttp2_valid,ttp2_why", 0),
      0u);
  for (int k = 0; k < 30; ++k) {
    const auto f = fields(csv[static_cast<std::size_t>(k) + 1]);
    ASSERT_EQ(f.size(), 11u);
    EXPECT_EQ(f[0], std::to_string(k + 1));
    const bool hidden = k >= 10 && k < 15;
    EXPECT_EQ(f[3], hidden ? "0" : "1") << "frame " << k << ": " << f[4];
    if (hidden) {
      EXPECT_TRUE(f[4] == "too_small" || f[4] == "missing") << f[4];
    }
    EXPECT_EQ(f[7], "1") << "TTP 2 stays visible";
    if (!hidden) {
      EXPECT_NEAR(std::stod(f[1]), 200.5 + k, 0.5);
    }
  }
  int overlays = 0;
  for (const auto& e : fs::directory_iterator(w.path / "out" / "overlay"))
    overlays += e.path().extension() == ".png";
  EXPECT_EQ(overlays, 30);
  EXPECT_TRUE(fs::exists(w.path / "out" / "summary.json"));
}

TEST(TrackCommand, ErrorsAreOneLineWithTheRightExitCode) {
  Workdir w;
  CommandResult r =
      run_tissueq("track --input /no/such/folder --out " + (w.path / "o").string(), w.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/no/such/folder"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  r = run_tissueq("track --input " + w.path.string() + " --out x --max-frames -3", w.path);
  EXPECT_EQ(r.code, 2) << r.err;

  cv::imwrite((w.path / "frames" / "a.png").string(),
              cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  std::ofstream(w.path / "scene.yaml") << scene_text() << "vision:\n  blur_kernel: 4\n";
  r = run_tissueq("track --input " + (w.path / "frames").string() + " --scene " +
                      (w.path / "scene.yaml").string() + " --out " + (w.path / "o").string(),
                  w.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("blur_kernel"), std::string::npos) << r.err;

  std::ofstream(w.path / "scene2.yaml") << scene_text();
  r = run_tissueq("track --input " + (w.path / "frames").string() + " --scene " +
                      (w.path / "scene2.yaml").string() + " --out " + (w.path / "o").string(),
                  w.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("64x48"), std::string::npos) << r.err;

  std::ofstream(w.path / "scene3.yaml") << scene_text() << "vision:\n  centre: middle\n";
  r = run_tissueq("track --input " + (w.path / "frames").string() + " --scene " +
                      (w.path / "scene3.yaml").string() + " --out " + (w.path / "o").string(),
                  w.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("vision.centre"), std::string::npos) << r.err;

  std::ofstream(w.path / "scene4.yaml") << "name: broken\ntissue: 3\n";
  r = run_tissueq("track --input " + (w.path / "frames").string() + " --scene " +
                      (w.path / "scene4.yaml").string() + " --out " + (w.path / "o").string(),
                  w.path);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("scene4.yaml"), std::string::npos) << r.err;
}
