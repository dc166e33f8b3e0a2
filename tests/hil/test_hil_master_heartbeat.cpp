// The master heartbeat on a real bus: a controller (tissueq-hil-hold, CanArm
// with master heartbeat 20 ms, drives' consumer time 500 ms) killed with
// SIGKILL: every emulated drive sends EMCY 0x8130 and faults within the consumer
// time of the master's last heartbeat; and stopped with SIGTERM (clean
// shutdown): no drive faults afterwards, their consumer entries are 0.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "hil_support.hpp"

namespace fi = tissueq::firmware_if;
namespace fs = std::filesystem;
using tissueq::hil::Master;
using tissueq::hil::Proc;
using tissueq::hil::Rx;

namespace {

// The VM sizing (hil_support.hpp, 1 s): the VM's own stalls (no controller
// cycle for up to 665 ms measured) must not trip the consumer while the
// controller runs; a robot PC uses 50 ms.
constexpr int kConsumerMs = tissueq::hil::kVmHeartbeatTimeoutMs;
// How late the emulator may see its consumer deadline. It wakes for it (poll
// timeout = the deadline), so natively that is scheduling latency (50 ms is
// generous); under qemu TCG on a loaded host the whole guest stalls (up to
// ~400 ms measured at load average 9 on 2 cores), hence 500 ms there. The exact
// bound (within 1 ms of the consumer time) is test_drive_consumer's, on
// simulated time; this test shows the whole chain on a real bus.
int slack_ms() {
  return std::getenv("TISSUEQ_IN_VM") != nullptr ? 500 : 50;
}

struct Files {
  fs::path dir;
  Files() {
    dir = fs::temp_directory_path() / ("tissueq-hil-mhb-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Files() { fs::remove_all(dir); }
  std::string operator()(const char* name) const { return (dir / name).string(); }
};

std::vector<std::string> hold(const char* hb, const std::string& timeout) {
  return {TISSUEQ_HIL_HOLD, tissueq::hil::kIface, hb, timeout};
}

}  // namespace

TEST(HilMasterHeartbeat, KilledControllerStopsEveryDriveWithinTheConsumerTime) {
  Files f;
  Master m;
  Proc emu(tissueq::hil::emulator("1-4"), "", f("emu.err"));
  Proc ctl(hold("20", std::to_string(kConsumerMs)), f("ctl.out"), f("ctl.err"));
  ASSERT_TRUE(tissueq::hil::wait_for_text(f("ctl.out"), "enabled", 60000))
      << tissueq::hil::read_text(f("ctl.err"));
  m.drain(500);  // half a second of steady running: the consumers are armed and fed
  ASSERT_EQ(tissueq::hil::read_text(f("ctl.out")).find("stopped"), std::string::npos)
      << tissueq::hil::read_text(f("ctl.out")) << tissueq::hil::read_text(f("emu.err"));
  const std::uint64_t t_kill = fi::realtime_us();
  ctl.signal(SIGKILL);
  EXPECT_EQ(ctl.wait(), 128 + SIGKILL);
  std::map<int, std::uint64_t> emcy_at;
  m.until(
      [&](const Rx& rx) {
        fi::Emcy e;
        if (fi::classify(rx.frame).kind == fi::FrameKind::kEmcy &&
            fi::decode_emcy(rx.frame, e) == fi::Result::kOk &&
            e.code == fi::emcy_code::kHeartbeatError && emcy_at.count(e.node) == 0)
          emcy_at[e.node] = rx.stamp_us;
        return emcy_at.size() == 4;
      },
      5000);
  std::uint64_t last_hb = 0;
  for (const Rx& rx : m.log())
    if (rx.frame.id == 0x77F && rx.stamp_us <= t_kill) last_hb = std::max(last_hb, rx.stamp_us);
  ASSERT_NE(last_hb, 0u) << "no master heartbeat seen before the kill";
  ASSERT_EQ(emcy_at.size(), 4u) << tissueq::hil::read_text(f("emu.err"));
  for (const auto& [node, t] : emcy_at) {
    const double since_hb_ms = static_cast<double>(t - last_hb) / 1000.0;
    const double since_kill_ms = static_cast<double>(t - t_kill) / 1000.0;
    std::printf("node %d: EMCY 0x8130 %.1f ms after the kill, %.1f ms after the last heartbeat\n",
                node, since_kill_ms, since_hb_ms);
    EXPECT_GT(since_hb_ms, kConsumerMs) << node;  // not before the consumer time
    EXPECT_LE(since_hb_ms, kConsumerMs + slack_ms()) << node;
    EXPECT_LE(since_kill_ms, kConsumerMs + slack_ms()) << node;
  }
  // The drives are in fault (statusword read by SDO: the SDO server still answers).
  for (std::uint8_t n = 1; n <= 4; ++n) {
    std::uint32_t sw = 0, abort = 0;
    ASSERT_EQ(m.sdo_read(n, 0x6041, 0, sw, abort), fi::SdoClient::State::kDone) << int(n);
    EXPECT_EQ(fi::decode_state(static_cast<std::uint16_t>(sw)), fi::DriveState::kFault) << int(n);
  }
  const std::string log = tissueq::hil::read_text(f("emu.err"));
  for (const char* node :
       {"node 1 EMCY 0x8130", "node 2 EMCY 0x8130", "node 3 EMCY 0x8130", "node 4 EMCY 0x8130"})
    EXPECT_NE(log.find(node), std::string::npos) << node << "\n" << log;
  EXPECT_NE(log.find("state fault"), std::string::npos) << log;
}

TEST(HilMasterHeartbeat, CleanShutdownLeavesNoHeartbeatEvent) {
  Files f;
  Master m;
  Proc emu(tissueq::hil::emulator("1-4"), "", f("emu.err"));
  Proc ctl(hold("20", std::to_string(kConsumerMs)), f("ctl.out"), f("ctl.err"));
  ASSERT_TRUE(tissueq::hil::wait_for_text(f("ctl.out"), "enabled", 60000))
      << tissueq::hil::read_text(f("ctl.err"));
  m.drain(300);
  ctl.signal(SIGTERM);
  EXPECT_EQ(ctl.wait(), 0) << tissueq::hil::read_text(f("ctl.out"));
  EXPECT_NE(tissueq::hil::read_text(f("ctl.out")).find("shutdown: ok"), std::string::npos);
  m.log().clear();
  m.drain(3 * kConsumerMs);  // three consumer times of master silence
  for (const Rx& rx : m.log()) {
    fi::Emcy e;
    if (fi::classify(rx.frame).kind == fi::FrameKind::kEmcy &&
        fi::decode_emcy(rx.frame, e) == fi::Result::kOk)
      ADD_FAILURE() << "EMCY 0x" << std::hex << e.code << " from node " << std::dec << int(e.node);
  }
  for (std::uint8_t n = 1; n <= 4; ++n) {
    std::uint32_t v = 1, abort = 0;
    ASSERT_EQ(m.sdo_read(n, 0x1016, 1, v, abort), fi::SdoClient::State::kDone) << int(n);
    EXPECT_EQ(v, 0u) << int(n);
    ASSERT_EQ(m.sdo_read(n, 0x6041, 0, v, abort), fi::SdoClient::State::kDone) << int(n);
    EXPECT_EQ(fi::decode_state(static_cast<std::uint16_t>(v)), fi::DriveState::kSwitchOnDisabled);
  }
}
