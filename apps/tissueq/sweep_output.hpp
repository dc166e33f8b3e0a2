#pragma once
// What `tissueq sweep` (cmd_sweep.cpp) and its Slurm side (cmd_sweep_slurm.cpp:
// --slurm, `sweep task`, `sweep collect`) share: the options, the stop
// signals, the run options (where a run runs), and the tables they write
// (DIR/runs.csv, sweep.csv, sweep.md, sweep.json).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::cli {

struct SweepOptions {
  std::vector<std::string> scenes;
  std::string seeds = "1-20";
  std::string out;
  int jobs = 2;
  bool no_baselines = false;
  // --slurm: submit a job array instead of running here.
  bool slurm = false;
  int array_max = 0;
  std::string partition;
  int time_limit_min = 60;
  int runs_per_task = 4;
  std::vector<std::string> sbatch_extra;
};

template <class T>
T value_or_throw(system::SweepResult<T> r, bool usage) {
  if (auto* e = std::get_if<system::SweepError>(&r)) {
    if (usage) throw UsageError(e->message);
    throw std::runtime_error(e->message);
  }
  return std::get<T>(std::move(r));
}

// SIGINT, SIGTERM (Slurm's time limit and scancel) and SIGHUP stop the sweep:
// forwarded to every child's group. The signal seen, or 0.
void install_sweep_stop_signals();
int sweep_stop_signal();
// jobs, this binary's revision, the stop poll, and where runs run (the Slurm
// job and task from the environment, the pid and host) for "started" records.
system::SweepRunOptions sweep_run_options(int jobs);

// Writes the four tables into `out`, prints sweep.md; the exit code: 0 all
// measured, 1 a run failed to run, 128 + stop when stopped.
int write_sweep_outputs(const std::filesystem::path& out, const std::vector<system::SweepRun>& runs,
                        const std::vector<system::RunRecord>& records, nlohmann::json meta,
                        const std::string& seeds, const std::string& revision, int stop);

// `sweep --slurm ...` (after the common checks).
int submit_slurm_sweep(const SweepOptions& o);
// The --slurm options and the `collect` and `task` subcommands of `sweep`.
void register_sweep_slurm(CLI::App* sweep, Registry& reg, SweepOptions& o);

}  // namespace tissueq::cli
