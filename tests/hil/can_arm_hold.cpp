// tissueq-hil-hold: the smallest controller, for HIL tests that kill one. CanArm
// on IFACE with the HIL configuration and the master heartbeat (HB_MS, drives'
// consumer time TIMEOUT_MS), enabled, holding every axis where it is until
// SIGINT/SIGTERM (then the clean shutdown; exit 0 when every drive acknowledged)
// or SIGKILL (which is the point: the drives must stop on their own).
//
//   tissueq-hil-hold IFACE HB_MS TIMEOUT_MS
// prints "enabled" once running, "stopped: <reason>" on a fail-safe read.
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "can_arm_rig.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  namespace hal = tissueq::hal;
  namespace rt = tissueq::rt;
  using tissueq::hal_can::CanArm;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IFACE HB_MS TIMEOUT_MS\n", argv[0]);
    return 2;
  }
  tissueq::hal_can::CanArmConfig cfg = tissueq::hil::hil_config();
  cfg.master_heartbeat_ms = static_cast<std::uint16_t>(std::atoi(argv[2]));
  cfg.master_heartbeat_timeout_ms = static_cast<std::uint16_t>(std::atoi(argv[3]));
  // What is tested is the drives' reaction to this process dying, not its own
  // supervision: tolerate VM stalls (1 s without TPDO or heartbeat).
  cfg.max_missed_tpdo = 100;
  cfg.heartbeat_timeout_us = 1000000;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  CanArm arm;
  if (!arm.configure(argv[1], cfg)) {
    std::fprintf(stderr, "configure: %s\n", arm.last_error());
    return 1;
  }
  if (!arm.enable()) {
    std::fprintf(stderr, "enable: %s\n", arm.last_error());
    return 1;
  }
  hal::ArmState st;
  hal::ArmCommand cmd;
  bool first = true;
  bool stopped = false;
  std::uint64_t next = CanArm::now_us();
  while (g_stop == 0) {
    const rt::Status r = arm.read(st);
    if (first) {
      cmd.position_m = st.position_m;
      std::printf("enabled\n");
      std::fflush(stdout);
      first = false;
    }
    if (r.is_fail_safe() && !stopped) {
      stopped = true;
      std::printf("stopped: %s\n", rt::to_string(r.reason));
      std::fflush(stdout);
    }
    (void)arm.write(cmd);
    next += cfg.period_us;
    tissueq::hil::sleep_until(next);
  }
  const rt::Status off = arm.disable();
  std::printf("shutdown: %s %s\n", off ? "ok" : "failed", arm.last_error());
  return off ? 0 : 1;
}
