// Interop through the real binaries, beyond one personality per bus
// (issue 14 items 6 and "Must show"):
//   InteropMixed    four different personalities on one bus: start-up to the
//                   SIGTERM shutdown with a ramp, and EMCY mid-run on the
//                   fixed-mapping drive (its quick stop goes in RPDO3)
//   InteropMinimal  minimal drives run the C1 episode to success and exit 0
//                   with every drive acknowledging the shutdown; a drive whose
//                   mandatory 0x1018 is truly missing is refused on the exact
//                   line naming object and abort code
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "interop_checks.hpp"

namespace iop = tissueq::hil::interop;

namespace {

constexpr const char* kMixed = "1:minimal,2:fixed-mapping,3:strict-remap,4:boots-in-fault";

iop::RunSpec spec(const char* name, const char* profile) {
  iop::RunSpec s;
  s.name = name;
  s.profile = profile;
  s.config = iop::image_camera_config(iop::run_dir(s.name));
  return s;
}

void done(const iop::RunSpec& s, const iop::Outcome& o) {
  iop::report_result(s, o);
  if (!::testing::Test::HasFailure()) iop::remove_run_dir(s.name);
}

}  // namespace

TEST(InteropMixed, FourPersonalitiesRampAndSigterm) {
  iop::RunSpec s = spec("mixed-ramp", kMixed);
  s.sigterm_after_ramp = true;
  const iop::Outcome o = iop::run(s, iop::g_policy);
  iop::expect_ramp_and_sigterm(s, o);
  // The fixed-mapping drive was commanded in RPDO3 (0x402), answered in TPDO3 (0x382).
  bool rpdo3 = false, tpdo3 = false;
  for (const auto& f : o.bus) {
    rpdo3 |= f.id == 0x402 && f.data.size() == 6;
    tpdo3 |= f.id == 0x382 && f.data.size() == 6;
  }
  EXPECT_TRUE(rpdo3);
  EXPECT_TRUE(tpdo3);
  done(s, o);
}

TEST(InteropMixed, EmcyOnTheFixedMappingDrive) {
  iop::RunSpec s = spec("mixed-emcy", kMixed);
  s.faults = {"--fault", "emcy:2:0x5530:100"};
  const iop::Outcome o = iop::run(s, iop::g_policy);
  std::uint64_t emcy = 0;
  for (const auto& f : o.bus)
    if (f.id == 0x082 && f.data.size() == 8 && f.data[0] == 0x30 && f.data[1] == 0x55)
      emcy = f.t_us;
  iop::expect_fault_stop(s, o, "device_fault", 2, 3, emcy, 0.0,
                         2 * iop::kPeriodMs + iop::slack_ms(), "emcy_stop");
  done(s, o);
}

// As test_hil_run's closed loop (its tolerances for a loaded host:
// kVmMaxMissedTpdo missed TPDOs, 2 s heartbeat timeout), with four minimal drives (0x1018 sub 0-1
// only, no 0x1016, no 0x60C2: SYNC period only, allow_sync_only as shipped).
TEST(InteropMinimal, C1ReachesSuccessOverVcanAndShutsDownCleanly) {
  iop::RunSpec s;
  s.name = "minimal-c1";
  s.profile = "minimal";
  s.config = iop::config_copy(iop::run_dir(s.name),
                              {iop::vm_max_missed_tpdo(),
                               {"heartbeat_timeout_us: 500000", "heartbeat_timeout_us: 2000000"}});
  s.timeout_s = 1200;
  const iop::Outcome o = iop::run(s, iop::g_policy);
  EXPECT_EQ(o.rc, 0) << o.out;
  ASSERT_TRUE(o.summary.is_object()) << "no summary.json";
  std::printf("summary: %s\n", o.summary.dump().c_str());
  EXPECT_TRUE(o.summary["success"].get<bool>());
  EXPECT_TRUE(o.summary["stopped_by_f17"].get<bool>());
  EXPECT_FALSE(o.summary["partial"].get<bool>());
  EXPECT_TRUE(o.summary["fault"].is_null()) << o.summary["fault"].dump();
  EXPECT_TRUE(o.summary["shutdown"]["acknowledged"].get<bool>()) << o.summary["shutdown"].dump();
  EXPECT_NE(o.out.find("no 0x1016: this drive does not supervise the master's heartbeat"),
            std::string::npos)
      << o.out;
  const std::uint64_t stop = iop::first_stop(o.bus);
  ASSERT_NE(stop, 0u) << "the shutdown's quick stop is not in the can log";
  for (int n = 1; n <= 4; ++n) {
    bool pre_op = false;
    for (const auto& f : o.bus)
      pre_op |= f.t_us > stop && f.id == 0x700u + static_cast<std::uint32_t>(n) &&
                f.data.size() == 1 && f.data[0] == 0x7F;
    EXPECT_TRUE(pre_op) << "drive " << n << " never said pre-operational after the stop";
  }
  const iop::Figures f = iop::figures(o, 0);
  iop::print_figures(s, o, f, "none");
  char line[128];
  std::snprintf(line, sizeof line, "[matrix] minimal-c1 actions=%d final_error_px=%.1f\n",
                o.summary["actions"].get<int>(), o.summary["final_error_px"].get<double>());
  iop::report(line);
  done(s, o);
}

TEST(InteropMinimal, MissingMandatoryIdentityIsRefusedNamingObjectAndAbortCode) {
  iop::RunSpec s = spec("minimal-no-1018", "minimal");
  s.faults = {"--fault", "sdo-abort:1:0x1018:0x06020000"};
  const iop::Outcome o = iop::run(s, iop::g_policy);
  const std::string line =
      "tissueq: " + s.config +
      ": arm start-up failed: start-up (identity): node 1 object 0x1018:1 (identity: vendor id) "
      "SDO read failed: abort 0x06020000 (object does not exist in the object dictionary); "
      "change: the drive lacks the CiA 301 mandatory identity; check arm.axes[].node: drive 1 "
      "state no_feedback statusword 0x0000 last EMCY 0x0000";
  bool found = false;
  std::istringstream in(o.out);
  for (std::string l; std::getline(in, l);) found |= l == line;
  EXPECT_TRUE(found) << "expected the line\n  " << line << "\nin\n" << o.out;
  iop::expect_refused(o, ".*arm start-up failed: .*");
  done(s, o);
}
