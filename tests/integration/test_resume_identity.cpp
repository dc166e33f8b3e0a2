// Checkpoints and resume (issue 15, item 2; docs/robustness.md): `tissueq
// train` stopped after k episodes (--stop-after, and a real SIGTERM) and then
// resumed writes a train.csv and a policy.json byte-identical to an
// uninterrupted run's; a checkpoint of another seed or scene is refused with
// one line; a folder's summary.json never vouches for another run's files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kScene = std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml";
const std::string kBudget = " --episodes 3 --actions 30 --quiet";

struct Outcome {
  int rc = -1;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Outcome tissueq(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(TISSUEQ_BIN) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(err)};
}

nlohmann::json json_of(const fs::path& p) {
  return nlohmann::json::parse(slurp(p));
}

class ResumeIdentity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_resume_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TQ_KEEP") == nullptr) fs::remove_all(dir_);
  }
  Outcome train(const std::string& out, const std::string& extra = "", int seed = 4) {
    return tissueq("train --scene " + kScene + " --seed " + std::to_string(seed) + kBudget +
                       " --out " + (dir_ / out).string() + extra,
                   dir_);
  }
  void expect_same_run(const std::string& a, const std::string& b) {
    const std::string csv = slurp(dir_ / a / "train.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_TRUE(csv == slurp(dir_ / b / "train.csv")) << "train.csv differs";
    const std::string pol = slurp(dir_ / a / "policy.json");
    ASSERT_FALSE(pol.empty());
    EXPECT_TRUE(pol == slurp(dir_ / b / "policy.json")) << "policy.json differs";
  }
  fs::path dir_;
};

TEST_F(ResumeIdentity, StoppedAfterEachEpisodeAndResumedIsByteIdentical) {
  ASSERT_EQ(train("whole").rc, 0);
  for (int k = 1; k <= 2; ++k) {
    const std::string d = "stop" + std::to_string(k);
    const Outcome stopped = train(d, " --stop-after " + std::to_string(k));
    ASSERT_EQ(stopped.rc, 130) << stopped.err;
    EXPECT_NE(stopped.err.find("checkpoint after episode " + std::to_string(k)), std::string::npos)
        << stopped.err;
    const auto s = json_of(dir_ / d / "summary.json");
    EXPECT_TRUE(s["partial"].get<bool>());
    EXPECT_EQ(s["checkpoint"]["episode"].get<int>(), k);
    EXPECT_FALSE(fs::exists(dir_ / d / "policy.json"));
    const Outcome resumed = train(d, " --resume " + (dir_ / d).string());
    ASSERT_EQ(resumed.rc, 0) << resumed.err;
    expect_same_run("whole", d);
    EXPECT_FALSE(json_of(dir_ / d / "summary.json")["partial"].get<bool>());
  }
}

TEST_F(ResumeIdentity, SigtermKeepsTheLastCheckpointAndResumeIsByteIdentical) {
  ASSERT_EQ(train("whole").rc, 0);
  const fs::path out = dir_ / "term";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(TISSUEQ_BIN, TISSUEQ_BIN, "train", "--scene", kScene.c_str(), "--seed", "4", "--episodes",
          "3", "--actions", "30", "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // SIGTERM as soon as the first checkpoint is there (whichever episode is
  // under way then, the resumed run must come out the same).
  for (int i = 0; i < 1200 && !fs::exists(out / "checkpoint.bin"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run ended before the signal";
  ASSERT_EQ(WEXITSTATUS(status), 130);
  const auto s = json_of(out / "summary.json");
  EXPECT_TRUE(s["partial"].get<bool>());
  ASSERT_GE(s["checkpoint"]["episode"].get<int>(), 1);
  ASSERT_EQ(train("term", " --resume " + out.string()).rc, 0);
  expect_same_run("whole", "term");
}

TEST_F(ResumeIdentity, CheckpointOfAnotherSeedOrSceneIsRefusedInOneLine) {
  ASSERT_EQ(train("a", " --stop-after 1").rc, 130);
  const Outcome other_seed = train("b", " --resume " + (dir_ / "a").string(), 5);
  EXPECT_EQ(other_seed.rc, 1);
  EXPECT_NE(other_seed.err.find("checkpoint.bin: written for another scene"), std::string::npos)
      << other_seed.err;
  EXPECT_EQ(std::count(other_seed.err.begin(), other_seed.err.end(), '\n'), 1) << other_seed.err;
  const std::string c2 = std::string(TISSUEQ_SCENES_DIR) + "/c2.yaml";
  const Outcome other_scene =
      tissueq("train --scene " + c2 + " --seed 4" + kBudget + " --out " + (dir_ / "c").string() +
                  " --resume " + (dir_ / "a").string(),
              dir_);
  EXPECT_EQ(other_scene.rc, 1);
  EXPECT_NE(other_scene.err.find("written for another scene"), std::string::npos)
      << other_scene.err;
  // A damaged file is refused too, naming it.
  std::string bytes = slurp(dir_ / "a" / "checkpoint.bin");
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(dir_ / "a" / "checkpoint.bin", std::ios::binary) << bytes;
  const Outcome corrupt = train("d", " --resume " + (dir_ / "a").string());
  EXPECT_EQ(corrupt.rc, 1);
  EXPECT_NE(corrupt.err.find("corrupt"), std::string::npos) << corrupt.err;
}

TEST_F(ResumeIdentity, ReRunIntoAUsedFolderNeverMixesTwoRuns) {
  ASSERT_EQ(train("d").rc, 0);
  ASSERT_TRUE(fs::exists(dir_ / "d" / "policy.json"));
  // A second run into d stopped after one episode: no old policy or plot
  // beside its summary, and its summary is its own.
  ASSERT_EQ(train("d", " --stop-after 1", 6).rc, 130);
  const auto s = json_of(dir_ / "d" / "summary.json");
  EXPECT_EQ(s["seed"].get<int>(), 6);
  EXPECT_TRUE(s["partial"].get<bool>());
  EXPECT_FALSE(fs::exists(dir_ / "d" / "policy.json"));
  for (const auto& e : fs::directory_iterator(dir_ / "d"))
    EXPECT_EQ(e.path().filename().string().find(".tissueq-staging"), std::string::npos);
}

}  // namespace
