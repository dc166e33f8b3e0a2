// End to end on C1 with a short budget: `tissueq train` (2 x 40 actions) then
// `tissueq test`, through the real binary. Checks the files, the CSV's row
// count, the summaries' fields, determinism (same seed, same train.csv), a
// policy / scene mismatch (one clear line, exit 1), an interrupted run marked
// partial, and `tissueq sweep` on one seed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "tissueq/learning/q_learner.hpp"

#include "../support/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using tissueq::test::slurp;

const std::string kScene = std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml";

struct Outcome {
  int rc = -1;
  std::string err;
};

Outcome tissueq(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(TISSUEQ_BIN) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

nlohmann::json json_of(const fs::path& p) {
  return nlohmann::json::parse(slurp(p));
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class ClosedLoopE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_e2e_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TQ_KEEP") == nullptr) fs::remove_all(dir_);
  }
  Outcome train(const std::string& out, int seed = 3) {
    return tissueq("train --scene " + kScene + " --seed " + std::to_string(seed) +
                       " --episodes 2 --actions 40 --quiet --out " + (dir_ / out).string(),
                   dir_);
  }
  fs::path dir_;
};

TEST_F(ClosedLoopE2E, TrainThenTestWritesEveryFileAndIsDeterministic) {
  ASSERT_EQ(train("a").rc, 0);
  for (const char* f : {"train.csv", "summary.json", "policy.json", "reward.png"})
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  const std::string csv = slurp(dir_ / "a" / "train.csv");
  EXPECT_EQ(csv.rfind("episode,action,reward,error_px,epsilon,alpha,occluded,q,td_error", 0), 0u);
  EXPECT_EQ(lines(csv), 1 + 2 * 40);  // header + one row per action
  const auto s = json_of(dir_ / "a" / "summary.json");
  EXPECT_EQ(s["scene"], "c1");
  EXPECT_EQ(s["seed"], 3);
  EXPECT_EQ(s["actions"], 80);
  EXPECT_FALSE(s["partial"].get<bool>());
  EXPECT_GT(s["final_weights_norm"].get<double>(), 0.0);
  EXPECT_TRUE(s.contains("wall_s") && s.contains("occluded"));

  ASSERT_EQ(train("b").rc, 0);
  EXPECT_EQ(csv, slurp(dir_ / "b" / "train.csv"));  // same seed, same run
  ASSERT_EQ(train("c", 4).rc, 0);
  EXPECT_NE(csv, slurp(dir_ / "c" / "train.csv"));  // another seed, another run

  const Outcome t =
      tissueq("test --scene " + kScene + " --policy " + (dir_ / "a/policy.json").string() +
                  " --actions 30 --quiet --out " + (dir_ / "t").string(),
              dir_);
  ASSERT_EQ(t.rc, 0) << t.err;
  for (const char* f : {"test.csv", "summary.json", "error.png", "frames.png", "episode.avi"})
    EXPECT_TRUE(fs::exists(dir_ / "t" / f)) << f;
  const auto ts = json_of(dir_ / "t" / "summary.json");
  for (const char* k : {"final_error_px", "success", "actions", "actions_to_success"})
    EXPECT_TRUE(ts.contains(k)) << k;
  EXPECT_LE(ts["actions"].get<int>(), 30);
  EXPECT_GT(ts["final_error_px"].get<double>(), 0.0);
  EXPECT_EQ(ts["success"].get<bool>(), ts["final_error_px"].get<double>() < 12.5);
  // The ground truth beside the tracked error: with both TTPs seen in the last
  // view the two agree to the tracker's accuracy (each TTP well under 1 px).
  const double truth = ts["true_final_error_px"].get<double>();
  EXPECT_GE(truth, 0.0);
  const std::string tcsv = slurp(dir_ / "t" / "test.csv");
  const std::string last = tcsv.substr(tcsv.rfind('\n', tcsv.size() - 2) + 1);
  std::stringstream cells(last);
  std::string cell;
  for (int i = 0; i <= 6; ++i) std::getline(cells, cell, ',');  // column 7: occluded
  if (cell == "0") {
    EXPECT_NEAR(truth, ts["final_error_px"].get<double>(), 2.0) << last;
  }
  EXPECT_FALSE(ts["partial"].get<bool>());
}

TEST_F(ClosedLoopE2E, StopWeightStartsAtTheSuccessValueUnlessThePaperDrawIsAsked) {
  // One action from C1's start (23 px from the goal): f17 is off, so no
  // update can touch w17 and the policy shows its starting value.
  const auto one = [&](const std::string& out, const std::string& extra) {
    return tissueq("train --scene " + kScene + " --seed 3 --episodes 1 --actions 1 --quiet " +
                       extra + " --out " + (dir_ / out).string(),
                   dir_);
  };
  ASSERT_EQ(one("prior", "").rc, 0);
  ASSERT_EQ(one("paper", "--stop-prior 0").rc, 0);
  const auto w17 = [&](const std::string& out) {
    return json_of(dir_ / out / "policy.json")["weights"][16].get<double>();
  };
  EXPECT_NEAR(w17("prior"), 0.08 / (1.0 - 0.9), 1e-12);  // success_reward / (1 - gamma)
  tissueq::learning::LearnerConfig cfg;
  cfg.seed = 3;
  EXPECT_EQ(w17("paper"), tissueq::learning::QLearner(cfg).weights()(16));  // the paper's draw
}

TEST_F(ClosedLoopE2E, PolicyForAnotherImageSizeIsOneClearLine) {
  // A policy trained on C1 rendered at 320 x 240, tested on C1 at 640 x 480.
  std::string yaml = slurp(kScene);
  const auto at = yaml.find("resolution: [640, 480]");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 22, "resolution: [320, 240]");
  std::ofstream(dir_ / "small.yaml") << yaml;
  ASSERT_EQ(tissueq("train --scene " + (dir_ / "small.yaml").string() +
                        " --seed 1 --episodes 1 --actions 5 --quiet --out " + (dir_ / "s").string(),
                    dir_)
                .rc,
            0);
  const Outcome t =
      tissueq("test --scene " + kScene + " --policy " + (dir_ / "s" / "policy.json").string() +
                  " --out " + (dir_ / "t").string(),
              dir_);
  EXPECT_EQ(t.rc, 1);
  EXPECT_EQ(lines(t.err), 1) << t.err;
  EXPECT_NE(t.err.find("320x240"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("640x480"), std::string::npos) << t.err;
  EXPECT_FALSE(fs::exists(dir_ / "t" / "summary.json")) << "refused before running";
}

// True once process `pid` has a handler for SIGINT (SigCgt in /proc/PID/status).
bool catches_sigint(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGINT - 1)) & 1u;
    }
  }
  return false;
}

TEST_F(ClosedLoopE2E, InterruptedTrainingIsMarkedPartialAndWritesNoPolicy) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir_ / "i").string();
    execl(TISSUEQ_BIN, TISSUEQ_BIN, "train", "--scene", kScene.c_str(), "--seed", "1", "--quiet",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the run is under way (the full 10 x 200 budget takes seconds):
  // first wait until the child catches SIGINT (a loaded machine can take longer
  // than any fixed pause to load the libraries and the scene), then a little more.
  bool catching = false;
  for (int i = 0; i < 600 && !catching; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    catching = catches_sigint(pid);
  }
  ASSERT_TRUE(catching) << "the train process never installed its SIGINT handler";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto s = json_of(dir_ / "i" / "summary.json");
  EXPECT_TRUE(s["partial"].get<bool>());
  EXPECT_LT(s["actions"].get<int>(), 2000);
  EXPECT_FALSE(fs::exists(dir_ / "i" / "policy.json"));
}

TEST_F(ClosedLoopE2E, SweepWritesTheTables) {
  const Outcome r = tissueq(
      "sweep --scenes " + kScene + " --seeds 5 --jobs 2 --out " + (dir_ / "sw").string(), dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string csv = slurp(dir_ / "sw" / "sweep.csv");
  EXPECT_EQ(lines(csv), 1 + 3);  // header + qlearning, random, broyden
  EXPECT_NE(csv.find("c1,qlearning,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("c1,broyden,1,"), std::string::npos) << csv;
  EXPECT_NE(slurp(dir_ / "sw" / "sweep.md").find("| c1 | random |"), std::string::npos);
  EXPECT_FALSE(json_of(dir_ / "sw" / "sweep.json")["partial"].get<bool>());
}

}  // namespace
