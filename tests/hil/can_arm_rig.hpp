#pragma once
// Shared by the CanArm HIL tests: the VM-tolerant configuration and the servo
// loop (read, then write, at the configured period on CLOCK_MONOTONIC).
#include <ctime>

#include "hil_support.hpp"
#include "tissueq/hal_can/can_arm.hpp"

namespace tissueq::hil {

inline hal_can::CanArmConfig hil_config() {
  hal_can::CanArmConfig c;
  // 10 ms: under qemu TCG the emulator and the test stall for several ms at a
  // time (2 ms cycles saw 6 TPDOs missed in a row); a robot PC runs 1 ms.
  c.period_us = 10000;
  c.heartbeat_ms = 20;
  // Sized for the VM's stalls (hil_support.hpp): 1 s and 100 missed TPDOs.
  c.heartbeat_timeout_us = static_cast<std::uint32_t>(kVmHeartbeatTimeoutMs) * 1000u;
  c.max_missed_tpdo = static_cast<std::uint8_t>(kVmMaxMissedTpdo);
  c.boot_timeout_us = 20000000;
  c.enable_timeout_us = 5000000;
  c.sdo_timeout_us = 500000;
  c.fault_reset_cycles = 100;
  c.shutdown_timeout_us = 5000000;
  // The drives stop on their own after 1 s without the master (VM stalls).
  c.master_heartbeat_ms = 20;
  c.master_heartbeat_timeout_ms = static_cast<std::uint16_t>(kVmHeartbeatTimeoutMs);
  return c;
}

inline void sleep_until(std::uint64_t t_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_us / 1000000u);
  ts.tv_nsec = static_cast<long>((t_us % 1000000u) * 1000u);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

// Runs the servo loop (read, then write) for up to `cycles` periods; `on_cycle`
// may change the command. The index of the first fail-safe read (cycles if none).
template <class F>
int servo(hal_can::CanArm& arm, int cycles, hal::ArmState& st, hal::ArmCommand& cmd, F&& on_cycle,
          rt::Status* first_bad = nullptr) {
  std::uint64_t next = hal_can::CanArm::now_us();
  for (int i = 0; i < cycles; ++i) {
    next += arm.master().config().period_us;
    sleep_until(next);
    const rt::Status r = arm.read(st);
    if (!r && first_bad != nullptr && first_bad->is_ok()) *first_bad = r;
    if (r.is_fail_safe()) return i;
    on_cycle(i, cmd);
    (void)arm.write(cmd);
  }
  return cycles;
}

}  // namespace tissueq::hil
