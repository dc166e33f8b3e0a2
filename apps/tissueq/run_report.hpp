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

#include "tissueq/system/run_config.hpp"
#include "tissueq/system/run_result.hpp"

namespace tissueq::cli {

inline constexpr int kExitFailSafe = 3;
inline constexpr int kExitShutdown = 4;

using RunReport = system::RunResult;

// Arm backend can: "run: IFACE: <bus load of the configured period and
// bitrate>" on stdout.
void print_can_bus_load(const system::RunConfig& cfg);

// Writes the outputs atomically (policy.json too after a whole training),
// prints the closing line (unless quiet) and any fault / shutdown failure on
// stderr; returns the exit code.
int write_run_outputs(const RunReport& r, const std::filesystem::path& out, bool quiet);

}  // namespace tissueq::cli
