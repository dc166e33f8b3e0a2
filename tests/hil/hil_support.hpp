#pragma once
// HIL test support: child processes (the emulator, cansend, candump) and a test
// master on a real SocketCAN bus (vcan0), all with bounded waits.
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tissueq/firmware_if/master.hpp"
#include "tissueq/firmware_if/socketcan.hpp"

namespace tissueq::hil {

namespace fi = tissueq::firmware_if;

inline const char* kIface = "vcan0";

// The tolerances every run-time HIL case uses in the VM (docs/hal_can_faults.md
// "No reruns"): sized from the largest stalls measured there on this 2-core
// host (qemu TCG, load up to 8), so that no stall of the guest can be taken for
// a fault. Measured: every drive silent for 36 SYNCs (350 ms; the emulator,
// which serves all drives, did not run) and no controller cycle for 665 ms (the
// controller's vCPU did not run). 100 missed TPDOs (1 s at 10 ms) is 2.8x the
// first; a 1 s heartbeat timeout -- the drives' heartbeats and the drives'
// consumer of the master's -- is 1.5x the second. A stall beyond these fails
// the case and the test prints its evidence from the can log; no case reruns.
constexpr int kVmMaxMissedTpdo = 100;
constexpr int kVmHeartbeatTimeoutMs = 1000;

// A child process; SIGTERM + wait on destruction. stdout goes to `out_file`,
// stderr to `err_file`, when given.
class Proc {
 public:
  explicit Proc(const std::vector<std::string>& argv, const std::string& out_file = "",
                const std::string& err_file = "");
  ~Proc();
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;
  int wait();  // exit status (or 128 + signal)
  // Non-blocking: true once the child has exited (`status` as wait()).
  bool poll(int& status);
  void stop();
  void signal(int sig);  // sends `sig` (e.g. SIGKILL); wait() collects the exit
  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

// Polls `file` (every 50 ms, up to `timeout_ms`) until it contains `text`.
bool wait_for_text(const std::string& file, const std::string& text, int timeout_ms);
// The whole file ("" if missing).
std::string read_text(const std::string& file);

// Runs a command to completion; its exit status.
int run(const std::vector<std::string>& argv);

struct Rx {
  fi::CanFrame frame;
  std::uint64_t stamp_us;
};

class Master {
 public:
  Master();  // opens vcan0 (the test fails if it cannot)
  bool send(const fi::CanFrame& f);
  // Collects frames until `done(rx)` returns true or `timeout_ms` passes;
  // true when `done` was satisfied. Every frame is appended to log().
  bool until(const std::function<bool(const Rx&)>& done, int timeout_ms);
  // Collects everything for `ms`.
  void drain(int ms);
  std::vector<Rx>& log() { return log_; }
  // Expedited SDO through fi::SdoClient; the final client state.
  fi::SdoClient::State sdo_read(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                std::uint32_t& value, std::uint32_t& abort);
  fi::SdoClient::State sdo_write(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                 std::uint32_t value, std::uint8_t size, std::uint32_t& abort);
  // Runs the CSP start-up plan on every node in parallel; true when all done.
  bool setup(const std::vector<std::uint8_t>& nodes, const fi::CspSetup& cfg);
  void nmt(fi::NmtCommand c, std::uint8_t node = 0);
  fi::SocketCan& bus() { return bus_; }

 private:
  fi::SocketCan bus_;
  std::vector<Rx> log_;
};

// The emulator binary (built alongside the tests).
std::vector<std::string> emulator(const std::string& nodes,
                                  const std::vector<std::string>& extra = {});
// Waits for the boot-up frame of every node in `nodes`.
bool wait_boot(Master& m, const std::vector<std::uint8_t>& nodes, int timeout_ms);

}  // namespace tissueq::hil
