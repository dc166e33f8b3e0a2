#pragma once
// One `tissueq run` of the interop matrix (test_hil_interop): the emulator
// with drive personalities (and faults), candump recording the bus, the run
// with --can-log; optionally SIGTERM once a target ramp has held (read live
// from candump). Then the figures from the run's can log.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hil_support.hpp"
#include "interop_log.hpp"

namespace tissueq::hil::interop {

extern std::string g_policy;  // argv[1]: the C1 policy (interop_checks.cpp)

// robot-vcan.yaml: 10 ms period, 500 ms heartbeat timeout, 20 ms producer.
constexpr double kPeriodMs = 10.0;
constexpr double kHeartbeatTimeoutMs = 500.0;
// The VM (qemu TCG on a shared 2-core host) stalls the whole guest by up to
// ~400 ms (docs/hal_can_faults.md); natively 50 ms.
double slack_ms();

struct RunSpec {
  std::string name;                 // folder name and report tag
  std::string profile;              // tissueq-drive-emu --profile
  std::vector<std::string> faults;  // "--fault", "KIND:..." pairs
  std::string config;               // tissueq run --config
  bool sigterm_after_ramp = false;  // SIGTERM once a ramp moved and held
  int timeout_s = 600;
};

struct Outcome {
  int rc = -1;
  std::string out;  // stdout + stderr of tissueq run
  nlohmann::json summary;
  std::vector<LogFrame> bus;  // the --can-log file (candump's when none)
  bool can_log = false;
  double wall_s = 0;
  std::uint64_t sigterm_us = 0;  // CLOCK_REALTIME of the SIGTERM (0: none sent)
};

// The run's folder: TMPDIR/tissueq-hil-interop-PID/NAME (kept on failure by
// the caller's choice: remove_run_dir).
std::string run_dir(const std::string& name);
void remove_run_dir(const std::string& name);

// configs/robot-vcan.yaml with the scene by absolute path and `edits`
// (from, to) applied (each must match), written to DIR/robot-vcan.yaml.
std::string config_copy(const std::string& dir,
                        const std::vector<std::pair<std::string, std::string>>& edits);
// The edit of configs/robot-vcan.yaml to the VM's TPDO tolerance
// (kVmMaxMissedTpdo = 100, hil_support.hpp).
std::pair<std::string, std::string> vm_max_missed_tpdo();
// The run-time cases' copy: that tolerance, everything else as shipped.
std::string stall_tolerant_config(const std::string& dir);
// The folder hil-run-interop.sh rendered the C1 rest frame into (0000.png and
// render.json, `tissueq render`'s line), beside the policy's folder.
std::string frames_dir();
// As stall_tolerant_config, with the `images` camera on that frame instead of
// the sim plant: the tracker sees the rest pose whatever the drives do, so a
// run exercises the bus (start-up, ramp, faults, shutdown) without the sim
// plant's OSMesa render, which under qemu TCG costs a minute per run. At 2
// frames/s: under TCG a PNG decode and its tracking take 100-200 ms of vCPU, so
// 10 frames/s starved the emulator and the loop (157 feedback PDOs late in a row).
std::string image_camera_config(const std::string& dir);

Outcome run(const RunSpec& spec, const std::string& policy);

// The figures of a run, printed as one "[matrix]" line and checked by the tests.
struct Figures {
  double startup_s = -1;       // summary.json startup_s
  double startup_log_ms = -1;  // first frame of the can log -> all drives enabled
  int startup_syncs = -1;      // SYNCs sent before all drives were enabled
  Feedback feedback;           // from the first enable operation to the stop
  double stop_ms = -1;         // evidence (heartbeat, EMCY, SIGTERM) -> first quick stop
  int stop_cycles = -1;        // SYNCs between the evidence and the quick stop
};
Figures figures(const Outcome& o, std::uint64_t evidence_us);
// Prints `line` and, in the VM, appends it to /tmp/vm-out/matrix.log.
void report(const char* line);
void print_figures(const RunSpec& spec, const Outcome& o, const Figures& f, const char* what);

}  // namespace tissueq::hil::interop
