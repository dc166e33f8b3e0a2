// The interop matrix through the real binaries (issue 14 item 6): for every
// drive personality of tissueq-drive-emu, four drives of it on vcan0 under
// `tissueq run --config configs/robot-vcan.yaml` (a copy tolerating
// kVmMaxMissedTpdo = 100 missed TPDOs, hil_support.hpp), three runs each:
//   RampAndSigterm  start-up, enable, a CSP ramp the positions follow, SIGTERM
//   HeartbeatLoss   node 3's heartbeat stops after 100 SYNCs in operation enabled
//   EmcyMidRun      node 2 sends EMCY 0x5530 and faults after 100 SYNCs
// and `no-csp`, refused at start-up with its documented line. Figures are
// printed as "[matrix]" lines (docs/hal_can.md "Interop matrix in the VM").
//   test_hil_interop POLICY.json [gtest flags]      (hil-run-interop.sh)
#include <gtest/gtest.h>

#include <string>

#include "interop_checks.hpp"

namespace iop = tissueq::hil::interop;

namespace {

class InteropMatrix : public ::testing::TestWithParam<const char*> {
 protected:
  iop::RunSpec spec(const char* what) const {
    iop::RunSpec s;
    s.name = std::string(GetParam()) + "-" + what;
    s.profile = GetParam();
    s.config = iop::image_camera_config(iop::run_dir(s.name));
    return s;
  }
  void TearDown() override {
    if (!HasFailure()) iop::remove_run_dir(name_);
  }
  iop::Outcome run(const iop::RunSpec& s) {
    name_ = s.name;
    return iop::run(s, iop::g_policy);
  }
  std::string name_;
};

}  // namespace

TEST_P(InteropMatrix, RampAndSigterm) {
  iop::RunSpec s = spec("ramp");
  s.sigterm_after_ramp = true;
  const iop::Outcome o = run(s);
  iop::expect_ramp_and_sigterm(s, o);
  iop::report_result(s, o);
}

TEST_P(InteropMatrix, HeartbeatLoss) {
  iop::RunSpec s = spec("heartbeat");
  s.faults = {"--fault", "heartbeat-stop:3:100"};
  const iop::Outcome o = run(s);
  // Exit 4: node 3 cannot confirm the shutdown's NMT pre-operational.
  const std::uint64_t last_hb = iop::last_frame(o, 0x703, iop::first_stop(o.bus));
  iop::expect_fault_stop(s, o, "heartbeat_lost", 3, 4, last_hb, iop::kHeartbeatTimeoutMs,
                         iop::kHeartbeatTimeoutMs + iop::kPeriodMs + iop::slack_ms(),
                         "heartbeat_stop");
  // Its TPDOs went on: the stop is the heartbeat's, not missing feedback.
  EXPECT_NE(iop::last_frame(o, 0x703), 0u);
  iop::report_result(s, o);
}

TEST_P(InteropMatrix, EmcyMidRun) {
  iop::RunSpec s = spec("emcy");
  s.faults = {"--fault", "emcy:2:0x5530:100"};
  const iop::Outcome o = run(s);
  std::uint64_t emcy = 0;
  for (const auto& f : o.bus)
    if (f.id == 0x082 && f.data.size() == 8 && f.data[0] == 0x30 && f.data[1] == 0x55)
      emcy = f.t_us;
  iop::expect_fault_stop(s, o, "device_fault", 2, 3, emcy, 0.0,
                         2 * iop::kPeriodMs + iop::slack_ms(), "emcy_stop");
  if (o.summary.is_object() && o.summary["fault"].is_object()) {
    EXPECT_EQ(o.summary["fault"]["emcy"], "0x5530");
  }
  iop::report_result(s, o);
}

INSTANTIATE_TEST_SUITE_P(Personalities, InteropMatrix,
                         ::testing::Values("full", "minimal", "fixed-mapping", "strict-remap",
                                           "boots-in-fault", "heartbeat-at-boot", "write-only-mode",
                                           "ms-period"),
                         [](const auto& p) {
                           std::string n = p.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// no-csp: 0x6502 without the CSP bit, refused in the probe before any write,
// with the line docs/hal_can.md documents (the node is whichever of the four
// answered the probe first).
TEST(InteropMatrixRefused, NoCspIsRefusedAtStartUpNamingTheModesObject) {
  iop::RunSpec s;
  s.name = "no-csp";
  s.profile = "no-csp";
  s.config = iop::image_camera_config(iop::run_dir(s.name));
  const iop::Outcome o = iop::run(s, iop::g_policy);
  iop::expect_refused(
      o,
      "tissueq: .*robot-vcan\\.yaml: arm start-up failed: start-up \\(identity\\): node ([1-4]) "
      "object 0x6502:0 \\(supported drive modes\\) = 0x00000065 has no CSP bit \\(bit 7\\): the "
      "drive cannot run cyclic synchronous position mode \\(0x6060 = 8\\); change: a drive or "
      "firmware with CSP for arm\\.axes\\[[0-3]\\] \\(tissueq runs CiA 402 axes in CSP only\\): "
      "drive \\1 state .*");
  iop::report_result(s, o);
  if (!::testing::Test::HasFailure()) iop::remove_run_dir(s.name);
}
