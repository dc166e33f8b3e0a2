#pragma once
// What `tissueq run` leaves in --out (summary.json, run.csv, error.png or
// reward.png), the closing line, and the exit code (docs/run.md):
//   0  ran, and the arm acknowledged the shutdown (interrupted or --seconds
//      runs too: summary.json has "partial": true)
//   3  a fail-safe stopped the run (fault on stderr and in summary.json)
//   4  the shutdown was not acknowledged (stderr names the drive); wins over 3
//   1  also when the --can-log file could not be written (after a clean run)
// (1 and 2 are the command line's: errors before the run, usage.)
// Before the run, an arm on CAN gets a bus-load line.
#include <filesystem>

#include "tissueq/apps/output_dir.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/system/run_result.hpp"

namespace tissueq::cli {

inline constexpr int kExitFailSafe = 3;
inline constexpr int kExitShutdown = 4;

using RunReport = system::RunResult;

// Arm backend can: "run: IFACE: <bus load of the configured period and
// bitrate>" on stdout.
void print_can_bus_load(const system::RunConfig& cfg);

// Writes the outputs as one transaction (policy.json first after a whole
// training, then run.csv, the plot, summary.json last), prints the closing
// line (unless quiet), each output that failed and any fault / shutdown
// failure on stderr; returns the exit code (1 also when an output failed,
// unless 3 or 4 apply).
int write_run_outputs(const RunReport& r, apps::OutputDir& out, bool quiet);

}  // namespace tissueq::cli
