// `tissueq run --config configs/sim-c1.yaml` end to end, through the real
// binary: a policy trained by `tissueq train` on scenes/c1.yaml (seed 2, which
// succeeds in `tissueq test`) is executed on the realtime executor with the
// plant in its own thread and the vision thread; C1 must reach success, the
// outputs must be there, SIGINT must end a (training) run cleanly (exit 0,
// partial, no policy.json),
// and a bad config must be one line with exit 1.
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

#include "../support/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using tissueq::test::sh;
using tissueq::test::slurp;

const std::string kSrc = TISSUEQ_SOURCE_DIR;

class RunSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tissueq-run-sim-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    train_rc_ = sh(std::string(TISSUEQ_BIN) + " train --scene " + kSrc +
                   "/scenes/c1.yaml --seed 2 --quiet --out " + (dir_ / "train").string() +
                   " >/dev/null 2>&1");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string policy() { return (dir_ / "train" / "policy.json").string(); }
  static std::string run_cmd(const std::string& out) {
    return std::string(TISSUEQ_BIN) + " run --config " + kSrc + "/configs/sim-c1.yaml --policy " +
           policy() + " --out " + (dir_ / out).string();
  }
  static inline fs::path dir_;
  static inline int train_rc_ = -1;
};

}  // namespace

TEST_F(RunSim, GreedyC1ReachesSuccessInRealTime) {
  ASSERT_EQ(train_rc_, 0);
  // 120 s budget: the episode takes a few seconds of wall time (docs/run.md).
  const int rc = sh(run_cmd("r") + " --seconds 120 >" + (dir_ / "r.out").string() + " 2>&1");
  EXPECT_EQ(rc, 0) << slurp(dir_ / "r.out");
  const auto j = nlohmann::json::parse(slurp(dir_ / "r" / "summary.json"));
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_FALSE(j["partial"].get<bool>());
  EXPECT_TRUE(j["stopped_by_f17"].get<bool>());
  EXPECT_LT(j["final_error_px"].get<double>(), j["success_error_px"].get<double>());
  EXPECT_EQ(j["arm"], "sim");
  EXPECT_EQ(j["exit_code"], 0);
  EXPECT_TRUE(j["fault"].is_null());
  EXPECT_TRUE(j["shutdown"]["acknowledged"].get<bool>());
  // The realtime executor ran the loop and measured it.
  EXPECT_GT(j["realtime"]["cycles"].get<int>(), 100);
  EXPECT_EQ(j["realtime"]["period_us"], 1000);
  EXPECT_EQ(j["realtime"]["phase_us"], 500.0);  // the executor's default: off the kernel's tick
  EXPECT_GT(j["realtime"]["wakeup_us"]["n"].get<int>(), 0);
  EXPECT_GE(j["realtime"]["wakeup_us"]["p99"].get<double>(),
            j["realtime"]["wakeup_us"]["p50"].get<double>());
  EXPECT_GT(j["vision"]["frames"].get<int>(), 0);
  EXPECT_EQ(j["plant"]["resets"], 1);
  // run.csv: a header and one row per decision.
  const std::string csv = slurp(dir_ / "r" / "run.csv");
  int rows = -1;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, j["decisions"].get<int>());
  EXPECT_TRUE(fs::exists(dir_ / "r" / "error.png"));
}

TEST_F(RunSim, SigintStopsATrainingRunCleanly) {
  // Mode train, 100 episodes of 3 actions (60 s of moves): the signal comes
  // once the first episode's checkpoint is in --out, i.e. after 3 decisions
  // and long before the last, however slow the machine (no wall-clock
  // guess); an interrupted training writes no policy.json.
  const fs::path cfg = dir_ / "train.yaml";
  std::ofstream(cfg) << "scene: " << kSrc << "/scenes/c1.yaml\narm: { backend: sim }\n"
                     << "camera: { backend: sim }\n"
                     << "policy: { mode: train, seed: 1, episodes: 100, actions: 3 }\n"
                     << "realtime: { period_us: 1000 }\n";
  const fs::path log = dir_ / "i.out";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string("exec ") + TISSUEQ_BIN + " run --config " + cfg.string() +
                            " --out " + (dir_ / "i").string() + " >" + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool checkpointed = false;
  for (int i = 0; i < 1200 && !checkpointed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    checkpointed = fs::exists(dir_ / "i" / "checkpoint.bin");
  }
  EXPECT_TRUE(checkpointed) << slurp(log);
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(st), 0) << slurp(log);
  const auto j = nlohmann::json::parse(slurp(dir_ / "i" / "summary.json"));
  EXPECT_EQ(j["mode"], "train");
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_TRUE(j["partial"].get<bool>());
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["shutdown"]["acknowledged"].get<bool>());
  EXPECT_GE(j["decisions"].get<int>(), 3);
  EXPECT_LT(j["decisions"].get<int>(), 300);
  EXPECT_FALSE(fs::exists(dir_ / "i" / "policy.json"));
}

TEST_F(RunSim, BadConfigIsOneLineAndExitOne) {
  const fs::path cfg = dir_ / "bad.yaml";
  std::ofstream(cfg) << "scene: " << kSrc << "/scenes/c1.yaml\narm: { backend: sim }\n"
                     << "camera: { backend: sim, fps: -3 }\n";
  const fs::path err = dir_ / "bad.err";
  const int rc = sh(std::string(TISSUEQ_BIN) + " run --config " + cfg.string() + " --policy " +
                    policy() + " --out " + (dir_ / "b").string() + " 2>" + err.string());
  EXPECT_EQ(rc, 1);
  EXPECT_EQ(slurp(err),
            "tissueq: " + cfg.string() + ":3: camera.fps: expected 0 < fps <= 1000, got -3\n");
}
