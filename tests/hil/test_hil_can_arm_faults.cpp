// The injections `tissueq run` must survive, at the CanArm level with the
// frame log (the --can-log mechanism) as the witness: a drive in fault at
// start, TPDOs lost at run time, a bus-off error frame. Each ends in a safe
// stop within its bound, in SYNCs between the fault's evidence (its kernel
// receive stamp in the log) and the first quick stop, with the reason
// recorded, and no RPDO1 setpoint steps further than the command ramp allows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "can_arm_rig.hpp"
#include "hil_support.hpp"
#include "tissueq/hal_can/frame_log.hpp"

namespace fi = tissueq::firmware_if;
namespace hal = tissueq::hal;
namespace rt = tissueq::rt;
using tissueq::hal_can::CanArm;
using tissueq::hal_can::FrameLog;
using tissueq::hal_can::LoggedFrame;
using tissueq::hil::Proc;

namespace {

constexpr double kStepM = 40e-6;  // the test's ramp: 40 um per cycle (4 mm/s)
// A stop is due in the cycle that sees the evidence or the next.
constexpr int kStopSyncs = 2;

std::vector<LoggedFrame> drain(FrameLog& ring) {
  std::vector<LoggedFrame> v;
  LoggedFrame r;
  while (ring.pop(r)) v.push_back(r);
  return v;
}

bool rpdo1(const LoggedFrame& r) {
  return r.tx && r.frame.id > 0x200 && r.frame.id <= 0x27F && r.frame.len == 6;
}
std::uint16_t cw(const LoggedFrame& r) {
  return fi::get_u16(r.frame.data);
}
std::int32_t target(const LoggedFrame& r) {
  return static_cast<std::int32_t>(fi::get_u32(r.frame.data + 2));
}

// Consecutive enable-operation RPDO1s of a node move at most one ramp step
// (counts_per_m 1e6: 40 counts, +1 of rounding). The largest step seen.
double check_steps(const std::vector<LoggedFrame>& log) {
  std::map<std::uint32_t, std::int32_t> last;
  double worst = 0;
  for (const LoggedFrame& r : log) {
    if (!rpdo1(r)) continue;
    if (cw(r) != fi::controlword::kEnableOperation) {
      last.erase(r.frame.id);
      continue;
    }
    const auto it = last.find(r.frame.id);
    if (it != last.end()) {
      const double d = std::fabs(static_cast<double>(target(r)) - it->second);
      worst = std::max(worst, d);
      EXPECT_LE(d, kStepM * 1e6 + 1.0) << "RPDO1 0x" << std::hex << r.frame.id;
    }
    last[r.frame.id] = target(r);
  }
  return worst;
}

std::uint64_t first_quick_stop(const std::vector<LoggedFrame>& log) {
  for (const LoggedFrame& r : log)
    if (rpdo1(r) && cw(r) == fi::controlword::kQuickStop) return r.realtime_us;
  return 0;
}

// SYNCs the arm sent strictly between two times: its cycles (a stall of the
// guest adds none), the bound of every stop below.
int syncs_between(const std::vector<LoggedFrame>& log, std::uint64_t from_us, std::uint64_t to_us) {
  int n = 0;
  for (const LoggedFrame& r : log)
    n += r.tx && r.frame.id == 0x080 && r.frame.len == 0 && r.realtime_us > from_us &&
                 r.realtime_us < to_us
             ? 1
             : 0;
  return n;
}

// Prints the stop's real time (the VM's stalls add to it) and its SYNCs, and
// checks the SYNCs: at most `max_syncs` cycles from the evidence.
void expect_stop_within(const char* what, const std::vector<LoggedFrame>& log,
                        std::uint64_t from_us, std::uint64_t stop_us, int max_syncs) {
  const int syncs = syncs_between(log, from_us, stop_us);
  std::printf("%s: %d SYNCs, %.1f ms (bound %d SYNCs); largest step %.0f counts\n", what, syncs,
              static_cast<double>(stop_us - from_us) / 1000.0, max_syncs, check_steps(log));
  EXPECT_LE(syncs, max_syncs) << what;
}

struct Rig {
  std::unique_ptr<FrameLog> ring = std::make_unique<FrameLog>();
  Proc emu;
  CanArm arm;
  hal::ArmState st;
  hal::ArmCommand cmd;
  rt::Status enabled;
  explicit Rig(const std::vector<std::string>& faults)
      : emu(tissueq::hil::emulator("1-4", faults)) {
    const tissueq::hal_can::CanArmConfig c = tissueq::hil::hil_config();
    EXPECT_TRUE(arm.configure(tissueq::hil::kIface, c)) << arm.last_error();
    arm.set_frame_log(ring.get());
    enabled = arm.enable();
  }
  // Ramps grasper 1 in +x by kStepM per cycle until fail-safe (or `cycles`).
  int ramp(int cycles, const std::function<void(int)>& each = {}) {
    EXPECT_FALSE(arm.read(st).is_fail_safe());
    cmd.position_m = st.position_m;
    return tissueq::hil::servo(arm, cycles, st, cmd, [&](int i, hal::ArmCommand& c) {
      c.position_m[0].x += kStepM;
      if (each) each(i);
    });
  }
};

}  // namespace

TEST(HilCanArmFaults, DriveInFaultAtStartIsRefusedNamingItAndItsEmcy) {
  Rig r({"--fault", "fault-at-start:1:0x7500"});
  EXPECT_EQ(r.enabled, rt::Status::error(rt::Reason::kDeviceFault));
  const std::string e = r.arm.last_error();
  std::printf("start-up refused: %s\n", e.c_str());
  EXPECT_NE(e.find("drive 1"), std::string::npos) << e;
  EXPECT_NE(e.find("state fault"), std::string::npos) << e;
  EXPECT_NE(e.find("0x7500"), std::string::npos) << e;
  for (const LoggedFrame& f : drain(*r.ring))
    if (rpdo1(f) && f.frame.id == 0x201) {
      EXPECT_NE(cw(f), fi::controlword::kEnableOperation);
    }
}

TEST(HilCanArmFaults, TpdosLostAtRunTimeStopAfterTheToleratedCycles) {
  // hil_config() tolerates kVmMaxMissedTpdo (100) misses: a VM stall makes
  // every node miss some in a row, and then the first axis (node 1) would be the
  // one reported (seen at 5 and at 20).
  constexpr int kMissed = tissueq::hil::kVmMaxMissedTpdo;
  Rig r({"--fault", "drop-tpdo:4:1:60"});
  ASSERT_TRUE(r.enabled) << r.arm.last_error();
  const int n = r.ramp(400);
  EXPECT_LT(n, 400);
  EXPECT_EQ(r.arm.master().fault().reason, rt::Reason::kMissingFeedback);
  EXPECT_EQ(r.arm.master().fault().node, 4);
  const std::vector<LoggedFrame> log = drain(*r.ring);
  std::uint64_t last_tpdo = 0;
  for (const LoggedFrame& f : log)
    if (!f.tx && f.frame.id == 0x184) last_tpdo = f.realtime_us;
  const std::uint64_t stop = first_quick_stop(log);
  ASSERT_GT(stop, last_tpdo);
  // The (kMissed + 1)-th cycle without it is the stop (+1: the SYNC's TPDO
  // arrives in the next cycle).
  expect_stop_within("last TPDO1 of node 4 -> quick stop", log, last_tpdo, stop,
                     kMissed + kStopSyncs);
  EXPECT_GE(syncs_between(log, last_tpdo, stop), kMissed) << "before the tolerated misses";
}

TEST(HilCanArmFaults, BusOffErrorFrameStopsInTheNextCycle) {
  Rig r({});
  ASSERT_TRUE(r.enabled) << r.arm.last_error();
  tissueq::hil::Master other;  // the controller's report, written raw on vcan0
  const int n = r.ramp(400, [&](int i) {
    if (i != 50) return;
    fi::CanFrame e;
    e.id = 0x040;  // CAN_ERR_BUSOFF
    e.flags = fi::frame_flag::kError;
    e.len = 8;
    other.send(e);
  });
  EXPECT_LT(n, 400);
  EXPECT_EQ(r.arm.master().fault().reason, rt::Reason::kBusOff);
  const std::vector<LoggedFrame> log = drain(*r.ring);
  std::uint64_t err = 0;
  for (const LoggedFrame& f : log)
    if (!f.tx && (f.frame.flags & fi::frame_flag::kError) != 0 && f.frame.id == 0x040)
      err = f.realtime_us;
  ASSERT_NE(err, 0u) << "the error frame is not in the frame log";
  const std::uint64_t stop = first_quick_stop(log);
  ASSERT_GT(stop, err);
  expect_stop_within("bus-off error frame -> quick stop", log, err, stop, kStopSyncs);
}

TEST(HilCanArmFaults, EmcyStopsInTheNextCycleWithTheRampIntact) {
  Rig r({"--fault", "emcy:2:0x5530:60"});
  ASSERT_TRUE(r.enabled) << r.arm.last_error();
  const int n = r.ramp(400);
  EXPECT_LT(n, 400);
  EXPECT_EQ(r.arm.master().fault().reason, rt::Reason::kDeviceFault);
  EXPECT_EQ(r.arm.master().fault().emcy_code, 0x5530);
  const std::vector<LoggedFrame> log = drain(*r.ring);
  std::uint64_t emcy = 0;
  for (const LoggedFrame& f : log)
    if (!f.tx && f.frame.id == 0x082 && fi::get_u16(f.frame.data) == 0x5530) emcy = f.realtime_us;
  const std::uint64_t stop = first_quick_stop(log);
  ASSERT_NE(emcy, 0u);
  ASSERT_GT(stop, emcy);
  expect_stop_within("EMCY 0x5530 of node 2 -> quick stop", log, emcy, stop, kStopSyncs);
}
