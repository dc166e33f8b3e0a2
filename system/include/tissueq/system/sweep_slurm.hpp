#pragma once
// `tissueq sweep --slurm` as a library (issue 18, item 4): the sweep's runs as
// a Slurm job array, in the local sweep's record format and resume rule
// (sweep.hpp). Submission plans the runs, keeps those without a measured
// record of this revision, cuts them into chunks (one array task = one chunk)
// and writes DIR/slurm/job.json (the plan and the chunks) and
// DIR/slurm/sweep.sbatch, then runs `sbatch --parsable`. Each task runs
// `<binary> sweep task DIR --chunk $SLURM_ARRAY_TASK_ID`: run_sweep() on its
// chunk with one job, a "started" run.json before each run, the final record
// after it. `sweep collect DIR` reads every run.json into the same tables as
// the local sweep; a run still "started" when its job is no longer queued or
// running (squeue) was killed (time limit, scancel, node) and is recorded as
// failed; a run with no run.json is missing. Re-submitting skips measured
// runs and redoes the rest. Not real-time: files, fork/exec of Slurm's tools.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

struct SlurmJobSpec {
  SweepSpec sweep;          // scenes and out made absolute by the submission
  std::string seeds;        // the --seeds text (job.json keeps it)
  std::string program;      // absolute path of the binary the tasks run
  std::string revision;     // its git revision (records of others are redone)
  int array_max = 0;        // --array=0-N%M; 0: no throttle
  std::string partition;    // "" : the cluster's default
  int time_limit_min = 60;  // per task: a hung run dies with its task
  int runs_per_task = 4;
  std::vector<std::string> sbatch_extra;  // more "#SBATCH ..." option words
  std::string sbatch = "sbatch";          // the tools, on PATH unless a path
  std::string squeue = "squeue";
};

// The job file's content: the spec and the chunks (indices into the plan).
struct SlurmJob {
  SlurmJobSpec spec;
  std::vector<std::vector<std::size_t>> chunks;
  std::vector<std::string> job_ids;  // every submission into DIR, oldest first
};

// Chunks of the runs still to do (no measured record of spec.revision).
std::vector<std::vector<std::size_t>> pending_chunks(const std::vector<SweepRun>& runs,
                                                     const SlurmJobSpec& spec);
// The batch script of `job` (bash, one array task per chunk). Paths quoted.
std::string sbatch_script(const SlurmJob& job);
std::string job_json(const SlurmJob& job);
SweepResult<SlurmJob> read_job(const std::filesystem::path& out_dir);

// Plans, writes DIR/slurm/{job.json,sweep.sbatch} and submits; returns the
// job with its new id appended. Refuses while an earlier job of DIR is still
// queued or running. Returns a job with no chunks (and submits nothing) when
// every run is measured.
SweepResult<SlurmJob> submit_sweep(const SlurmJobSpec& spec);

// Runs chunk `chunk` of DIR's job (inside the array task).
SweepResult<std::vector<RunRecord>> run_chunk(const std::filesystem::path& out_dir,
                                              std::size_t chunk, SweepRunOptions options);

// Whether Slurm still lists `job` ("123" or "123_4") as pending or running.
// squeue not answering for a job means ended. Error when squeue cannot run.
SweepResult<bool> slurm_job_active(const std::string& squeue, const std::string& job);

struct Collected {
  std::vector<SweepRun> runs;
  std::vector<RunRecord> records;
  std::size_t running = 0;  // started, their job still active (counted missing)
  std::size_t killed = 0;   // started, job ended: now failed records
};
// Reads DIR's records; writes a failed run.json for each killed run.
SweepResult<Collected> collect_sweep(const std::filesystem::path& out_dir);

// Runs argv (argv[0] looked up on PATH), returns its exit status (-1: could
// not run) and stdout.
struct ToolResult {
  int status = -1;
  std::string out;
};
ToolResult run_tool(const std::vector<std::string>& argv);

}  // namespace tissueq::system
