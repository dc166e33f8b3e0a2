// `tissueq sweep ... --slurm [--array-max M] [--partition P] [--time-limit MIN]
// [--runs-per-task K] [--sbatch-option WORD]...`: the sweep as a Slurm job
// array (system/sweep_slurm.hpp); `tissueq sweep task DIR --chunk K`: one
// array task (what the batch script runs); `tissueq sweep collect DIR`: the
// records into the local sweep's tables. docs/robustness.md "Sweeps on Slurm".
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "sweep_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/system/sweep_slurm.hpp"

namespace tissueq::cli {

namespace {

namespace sys = tissueq::system;
namespace fs = std::filesystem;

struct TaskOptions {
  std::string dir;
  int chunk = -1;
};

int run_task(const TaskOptions& t) {
  install_sweep_stop_signals();
  sys::SweepRunOptions ro = sweep_run_options(1);
  const auto records =
      value_or_throw(sys::run_chunk(t.dir, static_cast<std::size_t>(t.chunk), ro), false);
  std::size_t measured = 0;
  for (const auto& r : records) measured += r.outcome == sys::RunOutcome::measured ? 1 : 0;
  std::printf("chunk %d: %zu of %zu runs measured\n", t.chunk, measured, records.size());
  const int stop = sweep_stop_signal();
  return stop != 0 ? 128 + stop : 0;
}

int run_collect(const TaskOptions& t) {
  const auto c = value_or_throw(sys::collect_sweep(t.dir), false);
  const auto job = value_or_throw(sys::read_job(t.dir), false);
  nlohmann::json meta = {{"scenes", job.spec.sweep.scenes},
                         {"slurm_job_ids", job.job_ids},
                         {"slurm_running", c.running},
                         {"slurm_killed", c.killed}};
  if (c.running > 0)
    std::fprintf(stderr, "tissueq: sweep collect: %zu run(s) still running (counted missing)\n",
                 c.running);
  return write_sweep_outputs(t.dir, c.runs, c.records, meta, job.spec.seeds, job.spec.revision, 0);
}

}  // namespace

int submit_slurm_sweep(const SweepOptions& o) {
  if (o.array_max < 0 || o.array_max > 100000) throw UsageError("--array-max: must be 0..100000");
  sys::SlurmJobSpec s;
  s.sweep.scenes = o.scenes;
  s.sweep.seeds = value_or_throw(sys::parse_seeds(o.seeds), true);
  s.sweep.baselines = !o.no_baselines;
  s.sweep.out = o.out;
  s.seeds = o.seeds;
  s.program = fs::read_symlink("/proc/self/exe").string();
  if (const char* b = std::getenv("TISSUEQ_SLURM_BINARY"); b != nullptr && *b != 0) s.program = b;
  s.revision = git_revision();
  s.array_max = o.array_max;
  s.partition = o.partition;
  s.time_limit_min = o.time_limit_min;
  s.runs_per_task = o.runs_per_task;
  s.sbatch_extra = o.sbatch_extra;
  const auto job = value_or_throw(sys::submit_sweep(s), false);
  if (job.chunks.empty()) {
    std::printf(
        "sweep: every run of %s is measured: nothing submitted (collect with "
        "`tissueq sweep collect %s`)\n",
        o.out.c_str(), o.out.c_str());
    return 0;
  }
  std::size_t runs = 0;
  for (const auto& c : job.chunks) runs += c.size();
  std::printf(
      "sweep: submitted Slurm job %s: %zu runs in %zu array tasks (%s/slurm/sweep.sbatch);"
      " then `tissueq sweep collect %s`\n",
      job.job_ids.back().c_str(), runs, job.chunks.size(), o.out.c_str(), o.out.c_str());
  return 0;
}

void register_sweep_slurm(CLI::App* sub, Registry& reg, SweepOptions& o) {
  sub->add_flag("--slurm", o.slurm, "submit as a Slurm job array instead of running here");
  sub->add_option("--array-max", o.array_max, "--slurm: array tasks at once (0: no cap)")
      ->check(integer_in(0, 100000));
  sub->add_option("--partition", o.partition, "--slurm: the partition");
  sub->add_option("--time-limit", o.time_limit_min, "--slurm: minutes per array task")
      ->capture_default_str()
      ->check(integer_in(1, 525600));
  sub->add_option("--runs-per-task", o.runs_per_task, "--slurm: runs per array task")
      ->capture_default_str()
      ->check(integer_in(1, 100000));
  sub->add_option("--sbatch-option", o.sbatch_extra,
                  "--slurm: one more #SBATCH option, e.g. --account=lab (repeatable)");
  auto t = std::make_shared<TaskOptions>();
  CLI::App* collect =
      sub->add_subcommand("collect", "Tabulate a --slurm sweep's records (as the local sweep)");
  collect->add_option("dir", t->dir, "the sweep's --out folder")->required();
  reg.add(collect, [t] { return run_collect(*t); });
  auto k = std::make_shared<TaskOptions>();
  CLI::App* task = sub->add_subcommand("task", "One array task of a --slurm sweep (internal)");
  task->add_option("dir", k->dir, "the sweep's --out folder")->required();
  task->add_option("--chunk", k->chunk, "the chunk (SLURM_ARRAY_TASK_ID)")
      ->required()
      ->check(integer_in(0, 100000));
  reg.add(task, [k] { return run_task(*k); });
}

}  // namespace tissueq::cli
