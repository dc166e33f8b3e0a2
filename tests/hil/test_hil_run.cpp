// HIL closed loop: `tissueq run --config configs/robot-vcan.yaml` against four
// emulated CiA 402 drives on vcan0 (tissueq-drive-emu --nodes 1-4), with a sim
// plant watching the drives' actual positions as the camera. The greedy policy
// (trained on the host before the VM starts: hil-run-closed-loop.sh) must
// bring C1 to success over CAN, and the run must exit 0 after every drive
// acknowledged the shutdown, with every frame in the --can-log file; SIGINT
// must stop it the same clean way.
//   test_hil_run POLICY.json [gtest flags]
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil_support.hpp"

extern char** environ;

namespace {

std::string g_policy;

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A child with stdout and stderr to `log`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  if (posix_spawn(&pid, a[0], &fa, nullptr, a.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

class HilRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(g_policy.empty()) << "usage: test_hil_run POLICY.json";
    char tmpl[] = "/tmp/tq-hil-run-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    // The emulated drives stand for firmware on its own CPU: SCHED_FIFO 70
    // (chrt), so that the plant and the renderer sharing the VM's two slow
    // vCPUs cannot starve their heartbeats and TPDOs (a 500 ms heartbeat
    // loss was seen without it on a loaded host).
    std::vector<std::string> emu = {TISSUEQ_DRIVE_EMU, "--iface", "vcan0", "--nodes", nodes()};
    if (access("/usr/bin/chrt", X_OK) == 0) emu.insert(emu.begin(), {"/usr/bin/chrt", "-f", "70"});
    emu_ = spawn(emu, dir_ + "/emu.log");
    ASSERT_GT(emu_, 0);
  }
  void TearDown() override {
    if (emu_ > 0) {
      kill(emu_, SIGTERM);
      wait_exit(emu_);
    }
  }
  // The drives and the config of the run: four gantry axes (HilRun) or six
  // RCM joints (HilRunRcm).
  virtual std::string nodes() const { return "1-4"; }
  virtual std::string config_name() const { return "robot-vcan.yaml"; }
  // A subclass' own change to the config text.
  virtual std::string patch(const std::string& y) const { return y; }
  // configs/robot-vcan.yaml (or config_name()) with the fault tolerances
  // widened for a loaded CI host (kVmMaxMissedTpdo = 100 missed TPDOs,
  // hil_support.hpp; 2 s heartbeat timeout; instead of 5 and 500 ms): the
  // whole VM stalls for 100s of ms when the host is busy (a 260 ms wake-up
  // was measured at load 10), which this test of the closed loop must ride
  // through; the fault bounds at the shipped values are can8's
  // test_hil_run_faults. Same backends, period, axes, camera and policy.
  std::string tolerant_config() const {
    std::string y = slurp(std::string(TISSUEQ_SOURCE_DIR) + "/configs/" + config_name());
    auto replace = [&y](const std::string& from, const std::string& to) {
      const auto at = y.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) y.replace(at, from.size(), to);
    };
    replace("scene: ../scenes/c1.yaml",
            std::string("scene: ") + TISSUEQ_SOURCE_DIR + "/scenes/c1.yaml");
    replace("max_missed_tpdo: 5",
            "max_missed_tpdo: " + std::to_string(tissueq::hil::kVmMaxMissedTpdo));
    replace("heartbeat_timeout_us: 500000", "heartbeat_timeout_us: 2000000");
    y = patch(y);
    const std::string path = dir_ + "/ci-" + config_name();
    std::ofstream(path) << y;
    return path;
  }
  std::vector<std::string> run_argv(const std::string& out) const {
    return {TISSUEQ_BIN, "run",    "--config", tolerant_config(),
            "--policy",  g_policy, "--out",    dir_ + "/" + out};
  }
  // One closed-loop run to success and a clean shutdown (with --can-log);
  // returns summary.json.
  nlohmann::json run_to_success() {
    const auto t0 = std::chrono::steady_clock::now();
    auto argv = run_argv("r");
    argv.insert(argv.end(), {"--can-log", dir_ + "/can.log"});
    const pid_t run = spawn(argv, dir_ + "/run.log");
    EXPECT_GT(run, 0);
    if (run <= 0) return nullptr;
    const int rc = wait_exit(run);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log_ = slurp(dir_ + "/run.log");
    std::printf("%s\n", log_.c_str());
    EXPECT_EQ(rc, 0) << log_;
    const auto j = nlohmann::json::parse(slurp(dir_ + "/r/summary.json"));
    std::printf("HIL run: %s, %d actions, final error %.1f px, run %.1f s, wall %.1f s\n",
                j["success"].get<bool>() ? "success" : "no success", j["actions"].get<int>(),
                j["final_error_px"].get<double>(), j["run_s"].get<double>(), wall);
    std::printf("summary: %s\n", j.dump().c_str());
    EXPECT_EQ(j["arm"], "can");
    EXPECT_TRUE(j["success"].get<bool>());
    EXPECT_TRUE(j["stopped_by_f17"].get<bool>());
    EXPECT_FALSE(j["partial"].get<bool>());
    EXPECT_TRUE(j["fault"].is_null()) << j["fault"].dump();
    EXPECT_TRUE(j["shutdown"]["acknowledged"].get<bool>()) << j["shutdown"].dump();
    EXPECT_EQ(j["exit_code"], 0);
    EXPECT_EQ(j["can"]["malformed"], 0);
    // Kernel receive-queue drops (SO_RXQ_OVFL): reported, whatever the VM did.
    EXPECT_TRUE(j["can"]["rx_queue_dropped"].is_number_unsigned()) << j["can"].dump();
    EXPECT_GT(j["realtime"]["cycles"].get<int>(), 0);
    // --can-log: every frame in can-utils' format, none dropped; the first
    // lines are the start-up (NMT, SDO), and one SYNC (080) per cycle at least.
    const std::string can = slurp(dir_ + "/can.log");
    EXPECT_EQ(j["can_log"]["dropped"], 0);
    EXPECT_GT(j["can_log"]["frames"].get<int>(), 0);
    std::size_t lines = 0, syncs = 0;
    for (std::size_t p = 0; (p = can.find('\n', p)) != std::string::npos; ++p) ++lines;
    for (std::size_t p = 0; (p = can.find(" vcan0 080#", p)) != std::string::npos; ++p) ++syncs;
    EXPECT_EQ(lines, j["can_log"]["frames"].get<std::size_t>());
    EXPECT_GE(syncs, j["realtime"]["cycles"].get<std::size_t>());
    return j;
  }
  std::string dir_;
  std::string log_;  // the last run_to_success()'s stdout and stderr
  pid_t emu_ = -1;
};

}  // namespace

// configs/robot-rcm-vcan.yaml: the same C1 policy over six emulated drives
// (two RCM instruments: yaw, pitch, insertion each), the kinematics between.
class HilRunRcm : public HilRun {
 protected:
  std::string nodes() const override { return "1-6"; }
  std::string config_name() const override { return "robot-rcm-vcan.yaml"; }
};

// The same with a jaw axis on each instrument: eight drives, grasper 1's jaw
// on node 4, grasper 2's on node 8 (0 counts = 0.6 rad open, as the emulator
// boots); they close before the first episode and open_at_end opens them
// after the clean end.
class HilRunRcmJaws : public HilRunRcm {
 protected:
  std::string nodes() const override { return "1-8"; }
  std::string patch(const std::string& text) const override {
    std::string y = text;
    for (int g = 0; g < 2; ++g) {
      const auto at = y.find("near_port_m: 0.01 }");
      EXPECT_NE(at, std::string::npos);
      if (at != std::string::npos) y.replace(at, 19, "near_port_m: 0.01, jaw: true }");
    }
    const auto from = y.find("  axes:\n");
    const auto to = y.find("\n\n", from);
    EXPECT_NE(from, std::string::npos);
    EXPECT_NE(to, std::string::npos);
    if (from == std::string::npos || to == std::string::npos) return y;
    y.replace(from, to - from, R"(  axes:
    - { node: 1, counts_per_rad: 100000, offset_counts: -46365, min_rad: -1.0, max_rad: 1.0 }
    - { node: 2, counts_per_rad: 100000, offset_counts: 0, min_rad: -1.0, max_rad: 1.0 }
    - { node: 3, counts_per_m: 1000000, offset_counts: -67082, min_m: 0.02, max_m: 0.20 }
    - { node: 4, counts_per_m: 100000, offset_counts: -60000, min_m: 0.0, max_m: 1.0 }
    - { node: 5, counts_per_rad: 100000, offset_counts: 46365, min_rad: -1.0, max_rad: 1.0 }
    - { node: 6, counts_per_rad: 100000, offset_counts: 0, min_rad: -1.0, max_rad: 1.0 }
    - { node: 7, counts_per_m: 1000000, offset_counts: -67082, min_m: 0.02, max_m: 0.20 }
    - { node: 8, counts_per_m: 100000, offset_counts: -60000, min_m: 0.0, max_m: 1.0 }
  jaw: { closed: 0.05, open: 0.6, speed: 0.5, tolerance: 0.002, close_timeout_s: 30,
         open_at_end: true })");
    return y;
  }
};

TEST_F(HilRun, C1ReachesSuccessOverCanAndShutsDownCleanly) {
  (void)run_to_success();
}

TEST_F(HilRunRcm, C1ReachesSuccessOverSixRcmDrivesAndShutsDownCleanly) {
  (void)run_to_success();
  // Six drives started (one "run: arm node N: ..." line each).
  std::size_t drives = 0;
  for (std::size_t p = 0; (p = log_.find("run: arm node ", p)) != std::string::npos; ++p) ++drives;
  EXPECT_EQ(drives, 6u) << log_;
}

TEST_F(HilRunRcmJaws, C1ReachesSuccessOverEightDrivesWithTheJawsClosedThenOpened) {
  const nlohmann::json j = run_to_success();
  ASSERT_TRUE(j["jaws"].is_array()) << j.dump();
  ASSERT_EQ(j["jaws"].size(), 2u);
  for (const auto& jaw : j["jaws"]) {
    std::printf("jaw of grasper %d: closed in %d SYNCs, left %s at %.4f\n",
                jaw["grasper"].get<int>(), jaw["close_syncs"].get<int>(),
                jaw["state"].get<std::string>().c_str(), jaw["position"].get<double>());
    EXPECT_TRUE(jaw["close_reached"].get<bool>()) << jaw.dump();
    EXPECT_TRUE(jaw["opened"].get<bool>()) << jaw.dump();
    EXPECT_EQ(jaw["state"], "open") << jaw.dump();
    EXPECT_NEAR(jaw["position"].get<double>(), 0.6, 0.002) << jaw.dump();
    // 0.55 rad at 0.5 rad/s: 110 SYNCs of ramp at 10 ms, then the drive's lag.
    EXPECT_GE(jaw["close_syncs"].get<int>(), 110) << jaw.dump();
  }
}

TEST_F(HilRun, SigintStopsCleanly) {
  const pid_t run = spawn(run_argv("i"), dir_ + "/int.log");
  ASSERT_GT(run, 0);
  bool running = false;  // the drives are enabled and the loop runs
  for (int i = 0; i < 3000 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    running = slurp(dir_ + "/int.log").find("running at") != std::string::npos;
  }
  ASSERT_TRUE(running) << slurp(dir_ + "/int.log");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(run, SIGINT);
  const int rc = wait_exit(run);
  const std::string log = slurp(dir_ + "/int.log");
  std::printf("%s\n", log.c_str());
  EXPECT_EQ(rc, 0) << log;
  const auto j = nlohmann::json::parse(slurp(dir_ + "/i/summary.json"));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_TRUE(j["partial"].get<bool>());
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["fault"].is_null()) << j["fault"].dump();
  EXPECT_TRUE(j["shutdown"]["acknowledged"].get<bool>()) << j["shutdown"].dump();
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc >= 2) g_policy = argv[1];
  return RUN_ALL_TESTS();
}
