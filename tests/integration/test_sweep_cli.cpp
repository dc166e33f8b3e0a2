// `tissueq sweep` through the real binary (issue 15, item 3): strict seeds and
// scene stems (exit 2), a child that fails to run is an error named in
// sweep.md (exit 1), a re-run reuses matching runs and never shows stale ones,
// a scene path with a comma stays one CSV field, and SIGTERM / SIGHUP /
// SIGKILL to the sweep end its children (missing runs, never failures).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "../support/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using tissueq::test::slurp;

// c1 with a training budget of `episodes` x `actions`.
std::string scene_text(int episodes, int actions) {
  const std::string c1 = slurp(std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml");
  return std::regex_replace(c1, std::regex("training: \\{[^}]*\\}"),
                            "training: { episodes: " + std::to_string(episodes) +
                                ", actions_per_episode: " + std::to_string(actions) +
                                ", gamma: 0.9, success_reward: 0.08 }");
}

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_sweepcli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TQ_KEEP") == nullptr) fs::remove_all(dir_);
  }
  std::string write(const std::string& rel, const std::string& text) {
    const fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  // Runs tissueq with args (each one argument: no shell); rc and stderr.
  std::pair<int, std::string> tissueq(const std::vector<std::string>& args) {
    const pid_t pid = start(args);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stderr.txt")};
  }
  pid_t start(const std::vector<std::string>& args) {
    const std::string err = (dir_ / "stderr.txt").string(), out = (dir_ / "stdout.txt").string();
    std::vector<std::string> words{TISSUEQ_BIN};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (!std::freopen(err.c_str(), "w", stderr) || !std::freopen(out.c_str(), "w", stdout))
        ::_exit(120);
      ::execv(TISSUEQ_BIN, argv.data());
      ::_exit(121);
    }
    return pid;
  }
  fs::path dir_;
};

TEST_F(SweepCli, RefusesBadSeedsAndScenesThatShareAStem) {
  const std::string a = write("a/c1.yaml", scene_text(1, 5));
  const std::string b = write("b/c1.yaml", scene_text(1, 5));
  const std::string out = (dir_ / "out").string();
  for (const char* bad : {"1-2x", "2-3-9", "-1", "3-1", "1,1", "99999999999999999999"}) {
    const auto [rc, err] = tissueq({"sweep", "--scenes", a, "--seeds", bad, "--out", out});
    EXPECT_EQ(rc, 2) << bad << ": " << err;
    EXPECT_NE(err.find("--seeds: '"), std::string::npos) << err;
  }
  const auto [rc, err] = tissueq({"sweep", "--scenes", a, b, "--seeds", "1", "--out", out});
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("share the name 'c1'"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // refused before anything ran
}

TEST_F(SweepCli, SlurmOptionsCollectAndTaskAreStrict) {
  const std::string a = write("c1.yaml", scene_text(1, 5));
  const std::string out = (dir_ / "out").string();
  for (const auto& [args, option] :
       std::initializer_list<std::pair<std::vector<std::string>, std::string>>{
           {{"sweep", "--out", out, "--slurm"}, "--scenes: "},
           {{"sweep", "--scenes", a, "--slurm"}, "--out: "},
           {{"sweep", "--scenes", a, "--out", out, "--slurm", "--array-max", "-1"},
            "--array-max: "},
           {{"sweep", "--scenes", a, "--out", out, "--slurm", "--time-limit", "0"},
            "--time-limit: "},
           {{"sweep", "--scenes", a, "--out", out, "--slurm", "--runs-per-task", "0"},
            "--runs-per-task: "},
           {{"sweep", "task", out}, "--chunk"},
           {{"sweep", "collect"}, "dir"}}) {
    const auto [rc, err] = tissueq(args);
    EXPECT_EQ(rc, 2) << args.back() << ": " << err;
    EXPECT_NE(err.find(option), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(out));
  const auto [rc, err] = tissueq({"sweep", "collect", out});
  EXPECT_EQ(rc, 1) << err;
  EXPECT_NE(err.find("not a --slurm sweep folder"), std::string::npos) << err;
}

TEST_F(SweepCli, AFailedChildIsAnErrorAndStaleResultsAreNeverShown) {
  // A comma in the scene's folder: runs.csv must keep the path one field.
  const std::string scene = write("a,b/tiny.yaml", scene_text(1, 10));
  const std::vector<std::string> args{"sweep", "--scenes",       scene,   "--seeds",
                                      "1",     "--no-baselines", "--out", (dir_ / "out").string()};
  auto [rc, err] = tissueq(args);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(slurp(dir_ / "out" / "runs.csv").find(",\"" + scene + "\",qlearning,1,measured,0,"),
            std::string::npos)
      << slurp(dir_ / "out" / "runs.csv");
  // Unchanged: reused from its record, no child run.
  std::tie(rc, err) = tissueq(args);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(slurp(dir_ / "out" / "sweep.md").find("1 of 1 runs reused"), std::string::npos);
  // The scene became invalid: an error, its child's line named, no old result.
  write("a,b/tiny.yaml",
        std::regex_replace(scene_text(1, 10), std::regex("damping: 20"), "damping: -20"));
  std::tie(rc, err) = tissueq(args);
  EXPECT_EQ(rc, 1) << err;
  EXPECT_NE(err.find("1 run(s) failed to run"), std::string::npos) << err;
  const std::string md = slurp(dir_ / "out" / "sweep.md");
  EXPECT_NE(md.find("| tiny | qlearning | - | - | - | - | - | 1 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- tiny qlearning s1: train: exit 1: tissueq: "), std::string::npos) << md;
  EXPECT_NE(md.find("damping"), std::string::npos) << md;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "out" / "sweep.json"))["failed_to_run"], 1);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "tiny" / "qlearning" / "s1" / "test"));
}

// The sweep's children (pids whose parent is `sweep`), once there are n.
std::vector<pid_t> children_of(pid_t sweep, std::size_t n) {
  std::vector<pid_t> kids;
  for (int i = 0; i < 1000 && kids.size() < n; ++i) {
    kids.clear();
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream stat(e.path() / "stat");
      std::string line;
      std::getline(stat, line);
      const auto close = line.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream rest(line.substr(close + 2));
      char state = 0;
      pid_t ppid = 0;
      rest >> state >> ppid;
      if (ppid == sweep && state != 'Z') kids.push_back(std::stoi(name));
    }
    if (kids.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return kids;
}

TEST_F(SweepCli, SigtermOrSighupEndsTheChildrenAndTheirRunsAreMissing) {
  const std::string scene = write("long.yaml", scene_text(50, 200));
  for (const int sig : {SIGTERM, SIGHUP}) {
    const fs::path out = dir_ / ("out" + std::to_string(sig));
    const pid_t sweep = start({"sweep", "--scenes", scene, "--seeds", "1-2", "--no-baselines",
                               "--jobs", "2", "--out", out.string()});
    const auto kids = children_of(sweep, 2);
    ASSERT_EQ(kids.size(), 2u);
    ASSERT_EQ(::kill(sweep, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(sweep, &status, 0), sweep);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig) << status;
    for (const pid_t k : kids) EXPECT_FALSE(fs::exists("/proc/" + std::to_string(k))) << k;
    const std::string md = slurp(out / "sweep.md");
    EXPECT_NE(md.find("2 run(s) MISSING"), std::string::npos) << md;
    EXPECT_EQ(md.find("FAILED TO RUN"), std::string::npos) << md;
    EXPECT_NE(md.find("| long | qlearning | - |"), std::string::npos) << md;
  }
}

TEST_F(SweepCli, ChildrenDieWithASweepKilledBySigkill) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // orphans come back to this test
  const std::string scene = write("long.yaml", scene_text(50, 200));
  const pid_t sweep = start({"sweep", "--scenes", scene, "--seeds", "1-2", "--no-baselines",
                             "--jobs", "2", "--out", (dir_ / "out").string()});
  const auto kids = children_of(sweep, 2);
  ASSERT_EQ(kids.size(), 2u);
  ASSERT_EQ(::kill(sweep, SIGKILL), 0);
  ASSERT_EQ(::waitpid(sweep, nullptr, 0), sweep);
  for (const pid_t k : kids) {
    int status = 0;
    pid_t p = 0;
    for (int i = 0; i < 500 && p == 0; ++i) {
      p = ::waitpid(k, &status, WNOHANG);
      if (p == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(p, k) << "a child outlived the sweep";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  }
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
}

}  // namespace
