// hal_can::CanArm on vcan0 against four emulated drives (tissueq-drive-emu):
// start-up, a move, shutdown, and each injected fault ending in fail-safe or a
// start-up failure that names the drive. Runs natively or in the VM
// (run-in-vm.sh); the configuration is generous on timing because the VM is slow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "can_arm_rig.hpp"
#include "hil_support.hpp"
#include "tissueq/hal_can/can_arm.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanArm;
using tissueq::hal_can::CanArmConfig;
using tissueq::hil::Proc;

namespace {

using tissueq::hil::hil_config;
using tissueq::hil::servo;

struct Started {
  Proc emu;
  CanArm arm;
  hal::ArmState st;
  hal::ArmCommand cmd;
  rt::Status enabled;
  explicit Started(const std::vector<std::string>& faults)
      : emu(tissueq::hil::emulator("1-4", faults)) {
    EXPECT_TRUE(arm.configure(tissueq::hil::kIface, hil_config())) << arm.last_error();
    enabled = arm.enable();
  }
  void first_read() {
    ASSERT_FALSE(arm.read(st).is_fail_safe());
    cmd.position_m = st.position_m;
  }
};

}  // namespace

TEST(HilCanArm, StartupMoveAndCleanShutdown) {
  Started s({});
  ASSERT_TRUE(s.enabled) << s.arm.last_error();
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_EQ(s.arm.master().identity(a).product_code, 0x54510402u);
    EXPECT_EQ(s.arm.master().identity(a).device_type & 0xFFFFu, 0x0192u);
  }
  s.first_read();
  const hal::ArmCommand start = s.cmd;
  // Grasper 1 +1 mm in x, grasper 2 -0.5 mm in y, ramped at 4 mm/s (40 um per
  // 10 ms cycle), then held.
  rt::Status bad = rt::Status::ok();
  const int n = servo(
      s.arm, 100, s.st, s.cmd,
      [&](int i, hal::ArmCommand& c) {
        const double f = std::fmin(1.0, (i + 1) / 25.0);
        c.position_m[0].x = start.position_m[0].x + 0.001 * f;
        c.position_m[1].y = start.position_m[1].y - 0.0005 * f;
      },
      &bad);
  EXPECT_EQ(n, 100) << rt::to_string(bad.reason);
  EXPECT_NEAR(s.st.position_m[0].x, start.position_m[0].x + 0.001, 2e-6);
  EXPECT_NEAR(s.st.position_m[1].y, start.position_m[1].y - 0.0005, 2e-6);
  EXPECT_NEAR(s.st.position_m[0].y, start.position_m[0].y, 2e-6);
  for (int a = 0; a < s.st.axis_count; ++a)
    EXPECT_TRUE(s.st.axes[static_cast<std::size_t>(a)].enabled) << a;
  const rt::Status off = s.arm.disable();
  EXPECT_TRUE(off) << s.arm.last_error();
  // The receive queue as sized (rx_queue.hpp): the kernel doubles the request
  // and clamps it to net.core.rmem_max first.
  int rmem_max = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> rmem_max;
  ASSERT_GT(rmem_max, 0);
  const int request = fi::rx_buffer_request_bytes(4, hil_config().max_missed_tpdo);
  EXPECT_EQ(s.arm.receive_buffer_bytes(), 2 * std::min(request, rmem_max));
  std::printf("CanArm receive queue: %d B granted (request %d B, rmem_max %d B), %u dropped\n",
              s.arm.receive_buffer_bytes(), request, rmem_max,
              static_cast<unsigned>(s.arm.master().counters().rx_queue_dropped));
}

TEST(HilCanArm, HeartbeatStopEndsInFailSafe) {
  Started s({"--fault", "heartbeat-stop:3"});
  ASSERT_TRUE(s.enabled) << s.arm.last_error();
  // Node 3's last heartbeat was its boot-up; the loss is due the heartbeat
  // timeout (1 s in the VM sizing) after it at the latest, i.e. within 100
  // cycles of 10 ms from here, and read() says so in the cycle it is due (often
  // the very first: start-up took longer than that). Cycles, not ms: a stall of
  // the guest adds no cycle.
  const int n = servo(s.arm, 400, s.st, s.cmd, [&](int i, hal::ArmCommand& c) {
    if (i == 0) c.position_m = s.st.position_m;  // hold where the axes are
  });
  EXPECT_LE(n, tissueq::hil::kVmHeartbeatTimeoutMs / 10 + 1);
  EXPECT_EQ(s.arm.master().fault().reason, rt::Reason::kHeartbeatLost);
  EXPECT_EQ(s.arm.master().fault().node, 3);
  EXPECT_TRUE(s.arm.write(s.cmd).is_fail_safe());  // stays stopped
}

TEST(HilCanArm, EmcyEndsInFailSafeInTheCycleAfter) {
  Started s({"--fault", "emcy:2:0x5530:100"});
  ASSERT_TRUE(s.enabled) << s.arm.last_error();
  s.first_read();
  // The emulator sends the EMCY with the 101st SYNC it gets in Operation
  // enabled. Up to ~100 of those are ours (write i sends SYNC i + 1); under the
  // VM a few more can be the enable phase's, when the TPDO saying "enabled" came
  // late. read() sees the EMCY in the cycle after it (+ up to 3 of VM latency).
  const int n = servo(s.arm, 400, s.st, s.cmd, [](int, hal::ArmCommand&) {});
  EXPECT_GE(n, 90);
  EXPECT_LE(n, 104);
  EXPECT_EQ(s.arm.master().fault().reason, rt::Reason::kDeviceFault);
  EXPECT_EQ(s.arm.master().fault().node, 2);
  EXPECT_EQ(s.arm.master().fault().emcy_code, 0x5530);
}

TEST(HilCanArm, DrivesGoingSilentEndInMissingFeedback) {
  Started s({});
  ASSERT_TRUE(s.enabled) << s.arm.last_error();
  s.first_read();
  int stopped_at = -1;
  const int n = servo(s.arm, 400, s.st, s.cmd, [&](int i, hal::ArmCommand&) {
    if (i == 50) {
      s.emu.stop();  // power lost on every drive: no TPDO, no heartbeat
      stopped_at = i;
    }
  });
  // max_missed_tpdo = kVmMaxMissedTpdo: the next cycle without TPDO is
  // fail-safe (+1 for a TPDO of the last SYNC that may still have arrived).
  EXPECT_EQ(stopped_at, 50) << "stopped before the drives went silent";
  EXPECT_LE(n - stopped_at, tissueq::hil::kVmMaxMissedTpdo + 2);
  // Stopping the emulator waits for it to exit, which under the VM can outlast
  // the heartbeat timeout: then the heartbeat loss is what the next read sees.
  const rt::Reason r = s.arm.master().fault().reason;
  EXPECT_TRUE(r == rt::Reason::kMissingFeedback || r == rt::Reason::kHeartbeatLost)
      << rt::to_string(r);
}

TEST(HilCanArm, DroppedTpdosFailStartupNamingTheDrive) {
  Started s({"--fault", "drop-tpdo:4:1"});
  EXPECT_EQ(s.enabled, rt::Status::error(rt::Reason::kTimeout));
  const std::string e = s.arm.last_error();
  EXPECT_NE(e.find("drive 4"), std::string::npos) << e;
  EXPECT_NE(e.find("no_feedback"), std::string::npos) << e;
}

TEST(HilCanArm, MalformedFramesFailStartupAndAreCounted) {
  Started s({"--fault", "malformed:1"});
  EXPECT_FALSE(s.enabled);
  const std::string e = s.arm.last_error();
  EXPECT_NE(e.find("drive 1"), std::string::npos) << e;
  EXPECT_GT(s.arm.master().counters().malformed, 0u);
}
