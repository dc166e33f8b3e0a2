// Fault tests through `tissueq run --config configs/robot-vcan.yaml` against
// tissueq-drive-emu with each injection it supports: heartbeat loss, EMCY, a
// drive in fault at start, TPDOs lost at run time, malformed frames, and a
// bus-off error frame written raw on vcan0 (can-utils 2020.11 has no
// canerrsim). Each must end in a safe stop within its bound, with the reason on
// stderr / summary.json and a non-zero exit; candump records the bus, and no
// RPDO1 setpoint of an enabled axis may step further than the shaper allows.
// The run-time cases use a copy of the config sized for the VM's stalls
// (kVmMaxMissedTpdo = 100 missed TPDOs, a 1 s heartbeat timeout: hil_support.hpp),
// so that a stall of the guest is never taken for a fault, and bound each stop
// in SYNCs (the controller's cycles, which a stall of the guest does not add
// to) from the fault's evidence in the can log. No case runs twice: a stall
// beyond the sizing fails it, with its evidence printed (docs/hal_can_faults.md).
//   test_hil_run_faults POLICY.json [gtest flags]      (hil-run-faults.sh)
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil_support.hpp"
#include "run_fault_log.hpp"
#include "tissueq/firmware_if/codec.hpp"

namespace fi = tissueq::firmware_if;
namespace fs = std::filesystem;
using tissueq::hil::Proc;

namespace {

std::string g_policy;

// robot-vcan.yaml: 10 ms period, 500 ms heartbeat timeout (20 ms producer),
// 5 TPDO misses tolerated, 1 count = 1 um. Checked against the file in Bounds().
constexpr double kPeriodMs = 10.0;
constexpr int kShippedHeartbeatTimeoutUs = 500000;
constexpr double kHeartbeatPeriodMs = 20.0;
// The master's heartbeat (CanArmConfig default; the run config has no field):
// the drives' consumer time is heartbeat_timeout_us.
constexpr double kMasterHeartbeatMs = 10.0;
constexpr int kShippedMissedTpdo = 5;
// The run-time cases' copy (vm_sized_config). At the shipped 5 misses one
// stall of the emulator's vCPU before the injection stopped the TPDO-loss case
// on node 1 (every drive missed 6 in a row) instead of node 4; at 50 and 500 ms
// a stall still could (hal_can_faults.md), and the case was rerun.
constexpr int kMaxMissedTpdo = tissueq::hil::kVmMaxMissedTpdo;
constexpr double kHeartbeatTimeoutMs = tissueq::hil::kVmHeartbeatTimeoutMs;
// A stop is due in the cycle that sees the evidence or the next: at most this
// many SYNCs between the evidence (or the deadline) and the first quick stop.
constexpr int kStopSyncs = 2;

using Frame = tissueq::hil::LogFrame;
using tissueq::hil::controlword;
using tissueq::hil::first_quick_stop;
using tissueq::hil::is_rpdo1;
using tissueq::hil::parse_log;
using tissueq::hil::Silence;
using tissueq::hil::target;

// The shaper's largest step per cycle, in counts: limits_for_move(step_m,
// move_s, period) has max speed 1.25 x 2 x step_m / move_s; one period of it,
// at 1e6 counts/m. step_m and move_s are read from scenes/c1.yaml.
double max_step_counts() {
  std::ifstream in(std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::smatch m;
  const std::string text = s.str();
  static const std::regex step(R"(step_m:\s*([0-9.eE+-]+))"), move(R"(move_s:\s*([0-9.eE+-]+))");
  double step_m = 0, move_s = 0;
  if (std::regex_search(text, m, step)) step_m = std::stod(m[1]);
  if (std::regex_search(text, m, move)) move_s = std::stod(m[1]);
  EXPECT_GT(step_m, 0.0);
  EXPECT_GT(move_s, 0.0);
  return 1.25 * 2.0 * step_m / move_s * (kPeriodMs / 1000.0) * 1e6;
}

// Between consecutive "enable operation" RPDO1s (controlword 0x000F) of each
// node, the target moves at most one shaper step (+1 count of rounding). The
// largest step seen.
double check_setpoint_steps(const std::vector<Frame>& bus) {
  const double limit = max_step_counts() + 1.0;
  std::map<std::uint32_t, std::int32_t> last;
  double worst = 0;
  for (const Frame& f : bus) {
    if (!is_rpdo1(f)) continue;
    if (controlword(f) != fi::controlword::kEnableOperation) {
      last.erase(f.id);  // a stop or an enable step: the next setpoint starts anew
      continue;
    }
    const auto it = last.find(f.id);
    if (it != last.end()) {
      const double d = std::abs(static_cast<double>(target(f)) - it->second);
      worst = std::max(worst, d);
      EXPECT_LE(d, limit) << "RPDO1 0x" << std::hex << f.id << std::dec << " at " << f.t_us;
    }
    last[f.id] = target(f);
  }
  return worst;
}

struct Outcome {
  int rc = -1;
  std::string out;  // stdout + stderr of tissueq run
  nlohmann::json summary;
  std::vector<Frame> bus;
  bool can_log = false;  // bus is the run's --can-log (else candump's)
  double wall_s = 0;
};

// A VM stall beyond the sizing that the run's can log proves, as one line (""
// if none): while the arm ran, up to the first quick stop, either every drive
// was silent for the tolerated misses or nearly the heartbeat timeout (the
// emulator, which serves all four, did not run: the stop is then
// missing_feedback / heartbeat_lost of whichever drive comes first), or the
// controller ran no cycle for nearly the drives' heartbeat consumer time (they
// then fault with EMCY 0x8130). Neither can be the injected fault: a heartbeat
// or TPDO loss silences one drive, never all, and no injection stops the
// controller's cycle. Printed with a failing case's outcome; the case fails.
std::string stall_beyond_sizing(const Outcome& o) {
  const std::uint64_t stop = first_quick_stop(o.bus);
  if (stop == 0) return "";
  const Silence s = tissueq::hil::longest_silence(o.bus, stop);
  const double gap = tissueq::hil::longest_sync_gap(o.bus, stop);
  char line[200];
  if (s.syncs >= kMaxMissedTpdo || s.ms >= kHeartbeatTimeoutMs - 2 * kHeartbeatPeriodMs) {
    std::snprintf(line, sizeof line,
                  "every drive silent for %.1f ms (%d SYNCs; %d misses tolerated, heartbeat "
                  "timeout %.0f ms)",
                  s.ms, s.syncs, kMaxMissedTpdo, kHeartbeatTimeoutMs);
    return line;
  }
  if (gap >= kHeartbeatTimeoutMs - 2 * kMasterHeartbeatMs) {
    std::snprintf(line, sizeof line,
                  "no controller cycle for %.1f ms (the drives' heartbeat consumer: %.0f ms)", gap,
                  kHeartbeatTimeoutMs);
    return line;
  }
  return "";
}

class HilRunFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(g_policy.empty()) << "usage: test_hil_run_faults POLICY.json";
    dir_ = fs::temp_directory_path() /
           ("tissueq-hil-faults-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  // configs/robot-vcan.yaml sized for the VM (kMaxMissedTpdo missed TPDOs and
  // a kHeartbeatTimeoutMs heartbeat timeout instead of 5 and 500 ms; the scene
  // by absolute path); everything else as shipped.
  std::string vm_sized_config() const {
    std::string y =
        tissueq::hil::read_text(std::string(TISSUEQ_SOURCE_DIR) + "/configs/robot-vcan.yaml");
    auto replace = [&y](const std::string& from, const std::string& to) {
      const auto at = y.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) y.replace(at, from.size(), to);
    };
    replace("scene: ../scenes/c1.yaml",
            std::string("scene: ") + TISSUEQ_SOURCE_DIR + "/scenes/c1.yaml");
    replace("max_missed_tpdo: " + std::to_string(kShippedMissedTpdo),
            "max_missed_tpdo: " + std::to_string(kMaxMissedTpdo));
    replace(
        "heartbeat_timeout_us: " + std::to_string(kShippedHeartbeatTimeoutUs),
        "heartbeat_timeout_us: " + std::to_string(static_cast<int>(kHeartbeatTimeoutMs * 1000)));
    const std::string p = path("robot-vcan-vm-sized.yaml");
    std::ofstream(p) << y;
    return p;
  }
  static std::string shipped_config() {
    return std::string(TISSUEQ_SOURCE_DIR) + "/configs/robot-vcan.yaml";
  }

  // run() on the VM-sized config, once. A stall beyond the sizing is named
  // (the case then fails on its checks; its files stay in the test's folder).
  template <class F>
  Outcome run_time_case(const std::vector<std::string>& faults, F&& during) {
    Outcome o = run(vm_sized_config(), faults, during);
    const std::string stall = stall_beyond_sizing(o);
    if (!stall.empty())
      std::printf("VM stall beyond the sizing in the can log: %s\n", stall.c_str());
    return o;
  }

  // Runs the emulator with `faults`, candump and `tissueq run`; `during` is
  // called once the run prints "running at" (or never, if start-up fails).
  template <class F>
  Outcome run(const std::string& config, const std::vector<std::string>& faults, F&& during,
              int timeout_s = 600) {
    Outcome o;
    tissueq::hil::Master m;
    Proc dump({"candump", "-L", "-r", "4194304", "vcan0,0:0,#FFFFFFFF"}, path("bus.log"));
    fi::CanFrame marker;
    marker.id = 0x7E5;
    for (int i = 0;
         i < 100 && tissueq::hil::read_text(path("bus.log")).find("7E5#") == std::string::npos;
         ++i) {
      m.send(marker);
      m.drain(200);
    }
    // The drives stand for firmware on its own CPU: SCHED_FIFO 70 (chrt), as
    // test_hil_run does, so the VM's plant and renderer do not starve them.
    std::vector<std::string> emu_argv = tissueq::hil::emulator("1-4", faults);
    if (access("/usr/bin/chrt", X_OK) == 0)
      emu_argv.insert(emu_argv.begin(), {"/usr/bin/chrt", "-f", "70"});
    Proc emu(emu_argv, "", path("emu.log"));
    const auto t0 = std::chrono::steady_clock::now();
    Proc tq({TISSUEQ_BIN, "run", "--config", config, "--policy", g_policy, "--out", path("out"),
             "--can-log", path("can.log")},
            path("run.out"), path("run.err"));
    bool called = false;
    for (int i = 0; i < timeout_s * 10; ++i) {
      if (tq.poll(o.rc)) break;
      if (!called &&
          tissueq::hil::read_text(path("run.out")).find("running at") != std::string::npos) {
        called = true;
        during(m);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (o.rc < 0) {  // timed out: the test fails, the process must not linger
      tq.signal(SIGKILL);
      o.rc = tq.wait();
      ADD_FAILURE() << "tissueq run did not end within " << timeout_s << " s";
    }
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m.drain(300);
    emu.stop();
    dump.stop();
    o.out = tissueq::hil::read_text(path("run.out")) + tissueq::hil::read_text(path("run.err"));
    const std::string s = tissueq::hil::read_text(path("out") + "/summary.json");
    if (!s.empty()) o.summary = nlohmann::json::parse(s, nullptr, false);
    // The run's own --can-log is the witness (every frame the arm sent and
    // received, stamped); candump's recording of the whole bus when the run
    // wrote none (a start-up refused before the log was committed).
    o.bus = parse_log(path("can.log"));
    o.can_log = !o.bus.empty();
    if (!o.can_log) o.bus = parse_log(path("bus.log"));
    std::printf("%s: exit %d after %.1f s, %zu frames in %s\n%s\nemulator:\n%s\n",
                ::testing::UnitTest::GetInstance()->current_test_info()->name(), o.rc, o.wall_s,
                o.bus.size(), o.can_log ? "the --can-log file" : "candump's log", o.out.c_str(),
                tissueq::hil::read_text(path("emu.log")).c_str());
    return o;
  }

  // A fail-safe stop during the run: exit 3, the reason (and node) in
  // summary.json and on stderr, every axis quick-stopped.
  // `exit_code` 3; 4 when the faulty drive cannot acknowledge the shutdown
  // either (a drive without heartbeat never confirms NMT pre-operational).
  void expect_run_time_stop(const Outcome& o, const char* reason, int node, int exit_code = 3) {
    EXPECT_EQ(o.rc, exit_code) << o.out;
    EXPECT_TRUE(o.can_log) << "no --can-log file";
    ASSERT_TRUE(o.summary.is_object()) << "no summary.json";
    ASSERT_TRUE(o.summary["fault"].is_object()) << o.summary.dump();
    EXPECT_EQ(o.summary["fault"]["reason"], reason) << o.summary["fault"].dump();
    if (node >= 0) {
      EXPECT_EQ(o.summary["fault"]["node"], node) << o.summary["fault"].dump();
    }
    EXPECT_EQ(o.summary["exit_code"], exit_code);
    EXPECT_NE(o.out.find(std::string("fail-safe stop: fault ") + reason), std::string::npos)
        << o.out;
    std::map<std::uint32_t, bool> stopped;
    for (const Frame& f : o.bus)
      if (is_rpdo1(f) && controlword(f) == fi::controlword::kQuickStop) stopped[f.id] = true;
    EXPECT_EQ(stopped.size(), 4u) << "quick stop not sent to every axis";
    std::printf("largest setpoint step: %.0f counts (shaper limit %.0f)\n",
                check_setpoint_steps(o.bus), max_step_counts());
    // The stall figures: how long every drive was silent (the emulator not
    // running) right before the stop, and at most while the run ran.
    const std::uint64_t stop = first_quick_stop(o.bus);
    if (stop != 0) {
      const Silence at = tissueq::hil::silence_before(o.bus, stop);
      const Silence most = tissueq::hil::longest_silence(o.bus, stop);
      std::printf("longest gap between the controller's SYNCs while running: %.1f ms\n",
                  tissueq::hil::longest_sync_gap(o.bus, stop));
      std::printf(
          "all drives silent: %.1f ms (%d SYNCs) before the stop; while running at most %d "
          "SYNCs in a row (%.1f ms) without a frame of any drive; %d missed TPDOs tolerated\n",
          at.ms, at.syncs, most.syncs, most.ms, kMaxMissedTpdo);
    }
  }
  // A refused start-up: exit 1, one line naming the drive, no axis ever
  // commanded to move (no 0x000F RPDO1 to `node`).
  void expect_startup_refused(const Outcome& o, int node, const std::string& also) {
    EXPECT_EQ(o.rc, 1) << o.out;
    const std::string drive = "drive " + std::to_string(node);
    EXPECT_NE(o.out.find("arm start-up failed"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find(drive), std::string::npos) << o.out;
    if (!also.empty()) {
      EXPECT_NE(o.out.find(also), std::string::npos) << o.out;
    }
    for (const Frame& f : o.bus)
      if (is_rpdo1(f) && f.id == 0x200u + static_cast<std::uint32_t>(node)) {
        EXPECT_NE(controlword(f), fi::controlword::kEnableOperation) << "node " << node;
      }
    check_setpoint_steps(o.bus);
  }

  fs::path dir_;
};

// The stop's figures: real time (printed: the VM's stalls add to it) and
// SYNCs (the bound: at most `max_syncs` cycles from the evidence).
void expect_stop_within(const char* what, const std::vector<Frame>& bus, std::uint64_t from_us,
                        std::uint64_t stop_us, int max_syncs) {
  const int syncs = tissueq::hil::syncs_between(bus, from_us, stop_us);
  std::printf("%s: %d SYNCs, %.1f ms (bound %d SYNCs)\n", what, syncs,
              static_cast<double>(stop_us - from_us) / 1000.0, max_syncs);
  EXPECT_LE(syncs, max_syncs) << what;
}

}  // namespace

TEST(HilRunFaultsConfig, BoundsMatchRobotVcan) {
  const std::string y =
      tissueq::hil::read_text(std::string(TISSUEQ_SOURCE_DIR) + "/configs/robot-vcan.yaml");
  EXPECT_NE(y.find("period_us: 10000"), std::string::npos);
  EXPECT_NE(y.find("heartbeat_timeout_us: " + std::to_string(kShippedHeartbeatTimeoutUs)),
            std::string::npos);
  EXPECT_NE(y.find("max_missed_tpdo: " + std::to_string(kShippedMissedTpdo)), std::string::npos);
  EXPECT_NE(y.find("heartbeat_ms: 20"), std::string::npos);
  EXPECT_NE(y.find("counts_per_m: 1000000"), std::string::npos);
}

// The stall evidence on a hand-written log: SYNCs every 10 ms, the four drives
// answer the first two, then only the master talks for six cycles, then a
// heartbeat of node 2 ends the silence; a quick stop follows two SYNCs later.
TEST(HilRunFaultsLog, SilenceCountsTheSyncsSinceTheLastDriveFrame) {
  std::string log = "(100.000000) vcan0 201#0F0000000000\n";  // enable operation: running
  auto at = [](int ms) {
    char b[32];
    std::snprintf(b, sizeof b, "(%d.%06d) vcan0 ", 100 + ms / 1000, (ms % 1000) * 1000);
    return std::string(b);
  };
  for (int c = 0; c < 10; ++c) {
    log += at(10 * c) + "080#\n";  // SYNC
    if (c < 2)
      for (int n = 1; n <= 4; ++n)
        log += at(10 * c + 1) + "18" + std::to_string(n) + "#270600000000\n";
    log += at(10 * c + 2) + "77F#05\n";      // the master's heartbeat is no drive frame
    if (c == 7) log += at(75) + "702#05\n";  // node 2's heartbeat, 75 ms
  }
  log += at(95) + "201#020000000000\n";  // quick stop, 95 ms
  const auto bus = tissueq::hil::parse_log_text(log);
  ASSERT_EQ(bus.size(), 1u + 10u + 8u + 10u + 2u);
  const std::uint64_t stop = first_quick_stop(bus);
  EXPECT_EQ(stop, 100095000u);
  // Statusword 0x0627 is operation enabled: all four said so at 1 ms.
  EXPECT_EQ(tissueq::hil::all_enabled(bus), 100001000u);
  // Silence before the stop: 75 -> 95 ms, SYNCs at 80 and 90.
  const Silence end = tissueq::hil::silence_before(bus, stop);
  EXPECT_NEAR(end.ms, 20.0, 1e-9);
  EXPECT_EQ(end.syncs, 2);
  // Longest: after node 4's TPDO at 11 ms up to the heartbeat at 75 ms, SYNCs
  // at 20, 30, 40, 50, 60, 70.
  const Silence most = tissueq::hil::longest_silence(bus, stop);
  EXPECT_EQ(most.syncs, 6);
  EXPECT_NEAR(most.ms, 61.0, 1e-9);  // 11 -> 72 ms, the last frame before the heartbeat
}

TEST_F(HilRunFaults, HeartbeatLossStopsWithinTheTimeoutPlusOnePeriod) {
  const Outcome o = run_time_case({"--fault", "heartbeat-stop:3"}, [](tissueq::hil::Master&) {});
  std::uint64_t last_hb = 0;
  for (const Frame& f : o.bus)
    if (f.id == 0x703) last_hb = f.t_us;
  const std::uint64_t stop = first_quick_stop(o.bus);
  if (o.rc == 1) {
    // Start-up outlasted the heartbeat timeout: refused before any motion.
    expect_startup_refused(o, 3, "");
    return;
  }
  // Exit 4: node 3 cannot confirm the shutdown's NMT pre-operational (its
  // heartbeat is what is gone); the fail-safe stop is still the reason given.
  expect_run_time_stop(o, "heartbeat_lost", 3, 4);
  EXPECT_NE(o.out.find("shutdown not acknowledged"), std::string::npos) << o.out;
  ASSERT_NE(stop, 0u);
  ASSERT_NE(last_hb, 0u);
  // Node 3's last 0x703 is its boot-up, during start-up; the master
  // supervises heartbeats from its first cycle on (CanMaster::read_cycle), not
  // during the SDO set-up and enable. When start-up after that boot-up took
  // longer than the timeout (1.06 s once, TCG on a loaded host), the first
  // cycle is the stop: the bound runs from the later of the two.
  const std::uint64_t enabled = tissueq::hil::all_enabled(o.bus);
  ASSERT_NE(enabled, 0u) << "no TPDO1 says operation enabled for every drive";
  const double ms = static_cast<double>(stop - last_hb) / 1000.0;
  const std::uint64_t due =
      std::max(last_hb + static_cast<std::uint64_t>(kHeartbeatTimeoutMs * 1000), enabled);
  std::printf(
      "heartbeat loss: last heartbeat of node 3 -> quick stop %.1f ms, not before %.1f ms "
      "(the timeout); arm enabled %.1f ms after it\n",
      ms, kHeartbeatTimeoutMs, static_cast<double>(enabled - last_hb) / 1000.0);
  EXPECT_GE(ms, kHeartbeatTimeoutMs);
  ASSERT_GE(stop, due);
  expect_stop_within("heartbeat due -> quick stop", o.bus, due, stop, kStopSyncs);
}

TEST_F(HilRunFaults, EmcyStopsInTheNextCycle) {
  const Outcome o = run_time_case({"--fault", "emcy:2:0x5530:100"}, [](tissueq::hil::Master&) {});
  expect_run_time_stop(o, "device_fault", 2);
  EXPECT_EQ(o.summary["fault"]["emcy"], "0x5530");
  std::uint64_t emcy = 0;
  for (const Frame& f : o.bus)
    if (f.id == 0x082 && f.data.size() == 8 && f.data[0] == 0x30 && f.data[1] == 0x55)
      emcy = f.t_us;
  const std::uint64_t stop = first_quick_stop(o.bus);
  ASSERT_NE(emcy, 0u);
  ASSERT_GT(stop, emcy);
  expect_stop_within("EMCY 0x5530 of node 2 -> quick stop", o.bus, emcy, stop, kStopSyncs);
}

TEST_F(HilRunFaults, DriveInFaultAtStartIsRefusedNamingIt) {
  const Outcome o =
      run(shipped_config(), {"--fault", "fault-at-start:1:0x7500"}, [](tissueq::hil::Master&) {});
  // The EMCY 0x7500 left at power-on, before tissueq run listened: the
  // failure line names the drive and its state, and the last EMCY it saw
  // (0x0000 here; reading 0x603F would name the code: not done).
  expect_startup_refused(o, 1, "state fault");
  EXPECT_NE(o.out.find("stays in fault"), std::string::npos) << o.out;
}

TEST_F(HilRunFaults, TpdosLostAtRunTimeStopAfterTheToleratedCycles) {
  // Node 4's TPDOs stop after 50 SYNCs in operation enabled (0.5 s); the stop
  // comes kMaxMissedTpdo + 1 cycles later, about cycle 151. (With 300 and 50
  // tolerated, C1 on an idle host once succeeded after 327 cycles, before the
  // 51st miss: the run must still be moving when the fault comes.)
  const Outcome o = run_time_case({"--fault", "drop-tpdo:4:1:50"}, [](tissueq::hil::Master&) {});
  // Exit 4: without TPDOs node 4 cannot confirm the shutdown either.
  expect_run_time_stop(o, "missing_feedback", 4, 4);
  std::uint64_t last_tpdo = 0;
  for (const Frame& f : o.bus)
    if (f.id == 0x184) last_tpdo = f.t_us;
  const std::uint64_t stop = first_quick_stop(o.bus);
  ASSERT_GT(stop, last_tpdo);
  // The (kMaxMissedTpdo + 1)-th cycle without it is the stop (+1: the SYNC's
  // TPDO arrives in the next cycle); the executor never runs cycles back to
  // back, so the tolerated misses take at least kMaxMissedTpdo periods.
  expect_stop_within("last TPDO1 of node 4 -> quick stop", o.bus, last_tpdo, stop,
                     kMaxMissedTpdo + kStopSyncs);
  EXPECT_GE(tissueq::hil::syncs_between(o.bus, last_tpdo, stop), kMaxMissedTpdo)
      << "stopped before the tolerated misses";
}

TEST_F(HilRunFaults, MalformedFramesAreRefusedNamingTheDrive) {
  const Outcome o = run(shipped_config(), {"--fault", "malformed:1"}, [](tissueq::hil::Master&) {});
  expect_startup_refused(o, 1, "");
}

TEST_F(HilRunFaults, BusOffErrorFrameStopsInTheNextCycle) {
  std::uint64_t injected = 0;
  const Outcome o = run_time_case({}, [&](tissueq::hil::Master& m) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    fi::CanFrame e;  // what a controller reports on bus-off: class CAN_ERR_BUSOFF
    e.id = 0x040;
    e.flags = fi::frame_flag::kError;
    e.len = 8;
    m.send(e);
    injected = fi::realtime_us();
  });
  expect_run_time_stop(o, "bus_off", -1);
  std::uint64_t err = 0;
  for (const Frame& f : o.bus)
    if (f.error && f.id == 0x040) err = f.t_us;
  ASSERT_NE(err, 0u) << "the error frame is not on the bus log";
  ASSERT_NE(injected, 0u);
  const std::uint64_t stop = first_quick_stop(o.bus);
  ASSERT_GT(stop, err);
  expect_stop_within("bus-off error frame -> quick stop", o.bus, err, stop, kStopSyncs);
}

// The stall diagnosis on hand-made logs: SYNCs (and the master's heartbeat) every
// `step_ms` from 100 s, the controller skipping `gap_ms` after SYNC 5, then
// the quick stop; the drives answer none of them, and send heartbeats every
// 20 ms only if `alive`. A drive silence of the tolerated misses (or nearly
// the heartbeat timeout) or a controller gap of nearly the consumer time is a
// stall; shorter ones, or a log without a stop, are not.
TEST(HilRunFaultsLog, OnlyASilenceOrGapOfTheToleranceIsAStall) {
  auto outcome = [](int syncs, long step_ms, long gap_ms, bool alive, bool stop = true) {
    std::vector<std::pair<long, std::string>> ev = {{0, "201#0F0000000000"},
                                                    {1, "181#270600000000"}};
    long t = 0;
    for (int c = 1; c <= syncs; ++c) {
      t += step_ms + (c == 6 ? gap_ms : 0);
      ev.push_back({t, "080#"});
      ev.push_back({t, "77F#05"});  // the master's heartbeat: no drive frame
    }
    if (alive)
      for (long h = 3; h < t; h += 20) ev.push_back({h, "701#05"});
    if (stop) ev.push_back({t + 5, "201#020000000000"});
    std::stable_sort(ev.begin(), ev.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::string log;
    for (const auto& [ms, frame] : ev) {
      char b[48];
      std::snprintf(b, sizeof b, "(%ld.%06ld) vcan0 %s\n", 100 + ms / 1000, (ms % 1000) * 1000,
                    frame.c_str());
      log += b;
    }
    Outcome o;
    o.bus = tissueq::hil::parse_log_text(log);
    return o;
  };
  EXPECT_EQ(stall_beyond_sizing(outcome(kMaxMissedTpdo - 10, 10, 0, false)),
            "");  // 904 ms, 90 SYNCs
  EXPECT_NE(stall_beyond_sizing(outcome(kMaxMissedTpdo, 10, 0, false)).find("every drive silent"),
            std::string::npos);  // 50 SYNCs
  EXPECT_NE(stall_beyond_sizing(outcome(kMaxMissedTpdo, 5, 0, false)).find("every drive silent"),
            std::string::npos);  // 50 SYNCs in 250 ms
  EXPECT_NE(stall_beyond_sizing(outcome(10, 20, 800, false)).find("every drive silent"),
            std::string::npos);  // 10 SYNCs, 1004 ms: the heartbeat timeout
  EXPECT_EQ(stall_beyond_sizing(outcome(kMaxMissedTpdo, 10, 0, true)),
            "");  // the drives' heartbeats
  // Between SYNCs 5 and 6: the threshold (the drives' consumer time less two
  // master heartbeats, 980 ms), and 20 ms less.
  const auto thr = static_cast<long>(kHeartbeatTimeoutMs - 2 * kMasterHeartbeatMs);
  EXPECT_NE(stall_beyond_sizing(outcome(10, 10, thr - 10, true)).find("no controller cycle"),
            std::string::npos);
  EXPECT_EQ(stall_beyond_sizing(outcome(10, 10, thr - 30, true)), "");
  EXPECT_EQ(stall_beyond_sizing(outcome(kMaxMissedTpdo + 5, 10, 0, false, false)), "");  // no stop
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc >= 2) g_policy = argv[1];
  return RUN_ALL_TESTS();
}
