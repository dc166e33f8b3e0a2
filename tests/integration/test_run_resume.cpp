// `tissueq run` in train mode (System, realtime executor, sim plant thread):
// a checkpoint after every episode, written off the real-time thread; SIGTERM
// keeps the last one and says so (stderr, summary.json); --resume continues
// from it to a whole training with policy.json; a checkpoint of another
// config is refused in one line (docs/run.md, "Checkpoints and resume").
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

int rows_of(const fs::path& csv) {
  int n = -1;  // the header
  for (char c : slurp(csv)) n += c == '\n';
  return n;
}

TEST(RunResume, SigtermKeepsTheCheckpointAndResumeFinishesTheTraining) {
  const fs::path dir =
      fs::temp_directory_path() / ("tissueq-run-resume-" + std::to_string(getpid()));
  fs::create_directories(dir);
  // 3 episodes of 6 actions (0.2 s each): about 4 s of moves.
  const fs::path cfg = dir / "train.yaml";
  std::ofstream(cfg) << "scene: " << kSrc << "/scenes/c1.yaml\narm: { backend: sim }\n"
                     << "camera: { backend: sim }\n"
                     << "policy: { mode: train, seed: 1, episodes: 3, actions: 6 }\n"
                     << "realtime: { period_us: 1000 }\n";
  const fs::path out = dir / "o", log = dir / "o.log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string("exec ") + TISSUEQ_BIN + " run --config " + cfg.string() +
                            " --out " + out.string() + " >" + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 2400 && !fs::exists(out / "checkpoint.bin"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(st), 0) << slurp(log);
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  if (!j["partial"].get<bool>()) GTEST_SKIP() << "the training ended before the signal";
  const int k = j["checkpoint"]["episode"].get<int>();
  EXPECT_GE(k, 1);
  EXPECT_NE(slurp(log).find("checkpoint after episode " + std::to_string(k)), std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(out / "policy.json"));

  // Resumed: the remaining episodes only, then the policy.
  const int rc = sh(std::string(TISSUEQ_BIN) + " run --config " + cfg.string() + " --out " +
                    out.string() + " --resume " + out.string() + " >" + log.string() + " 2>&1");
  ASSERT_EQ(rc, 0) << slurp(log);
  const auto r = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(r["partial"].get<bool>()) << r.dump(2);
  EXPECT_TRUE(r["policy_written"].get<bool>());
  EXPECT_EQ(r["checkpoint"]["episode"].get<int>(), 3);
  EXPECT_EQ(r["checkpoint"]["resumed_from"], (out / "checkpoint.bin").string());
  EXPECT_EQ(rows_of(out / "run.csv"), 18);
  EXPECT_EQ(r["plant"]["resets"].get<int>(), 3 - k);  // this process ran only the rest
  EXPECT_TRUE(fs::exists(out / "policy.json"));

  // Another config's checkpoint: one line, exit 1, nothing run.
  const fs::path other = dir / "other.yaml";
  std::ofstream(other) << slurp(cfg) << "# another config\n";
  const fs::path err = dir / "other.err";
  EXPECT_EQ(sh(std::string(TISSUEQ_BIN) + " run --config " + other.string() + " --out " +
               (dir / "x").string() + " --resume " + out.string() + " 2>" + err.string()),
            1);
  EXPECT_NE(slurp(err).find("checkpoint.bin: written for another scene, configuration or binary"),
            std::string::npos)
      << slurp(err);
  fs::remove_all(dir);
}

}  // namespace
