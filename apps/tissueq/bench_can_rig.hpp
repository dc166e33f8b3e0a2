#pragma once
// The socket benches' rig (bench_can.cpp, bench_can_socket_loaded.cpp): the
// drive emulator as a child process and the CanArm configuration they run.
#include <sys/types.h>

#include <string>
#include <vector>

#include "tissueq/hal_can/can_arm.hpp"

namespace tissueq::cli {

// `name` in the directory of this program (/proc/self/exe).
std::string sibling(const char* name);

// A child process (posix_spawn); SIGTERM + wait on scope exit. Throws
// std::runtime_error if it cannot be started.
struct Child {
  pid_t pid = -1;
  explicit Child(const std::vector<std::string>& argv);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
};

// The emulator's four drives on `iface` (`emulator` empty: tissueq-drive-emu
// next to this program).
std::vector<std::string> emulator_argv(const std::string& emulator, const std::string& iface);

// Four axes at `period_us`, `max_missed` TPDO misses tolerated in a row, the
// heartbeat timeout (both ways: the drives' heartbeats and their consumer of
// ours) `heartbeat_timeout_ms`, the start-up timeouts of a slow VM.
hal_can::CanArmConfig bench_arm_config(int period_us, int max_missed, int heartbeat_timeout_ms);

}  // namespace tissueq::cli
