// `tissueq sweep --scenes F... --seeds 1-20 --out DIR [--jobs N]`: train and
// test every (scene, seed), and run the baselines (random actions, Broyden
// servo) on the same scenes and seeds, each in a child process of this same
// binary (at most N at once). The plan, the children, the per-run records and
// the tables are tissueq::system's sweep (system/sweep.hpp); this file parses
// the options, calls it and prints. Writes DIR/runs.csv, DIR/sweep.csv,
// DIR/sweep.md and DIR/sweep.json (docs/reproduction.md "Sweep files").
// Exit: 0 every run measured; 1 a run failed to run (named in sweep.md);
// 128 + signal when SIGINT/SIGTERM/SIGHUP stopped it (runs not finished are
// "missing"; a re-run into DIR redoes only those and any stale ones).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run_output.hpp"
#include "sweep_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::cli {

namespace {

namespace sys = tissueq::system;

std::atomic<int> g_stop_signal{0};
extern "C" void on_sweep_stop_signal(int sig) {
  g_stop_signal.store(sig);
}

}  // namespace

void install_sweep_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_sweep_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
}

int sweep_stop_signal() {
  return g_stop_signal.load();
}

sys::SweepRunOptions sweep_run_options(int jobs) {
  sys::SweepRunOptions ro;
  ro.jobs = jobs;
  ro.revision = git_revision();
  ro.stop_requested = [] { return g_stop_signal.load(); };
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const char* job = std::getenv("SLURM_JOB_ID");
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (array != nullptr && task != nullptr)
    ro.start.slurm_job = std::string(array) + "_" + task;
  else if (job != nullptr)
    ro.start.slurm_job = job;
  ro.start.started_by = (ro.start.slurm_job.empty() ? "local" : "slurm job " + ro.start.slurm_job) +
                        " pid " + std::to_string(::getpid()) + " on " + host;
  return ro;
}

int write_sweep_outputs(const std::filesystem::path& out, const std::vector<sys::SweepRun>& runs,
                        const std::vector<sys::RunRecord>& records, nlohmann::json meta,
                        const std::string& seeds, const std::string& revision, int stop) {
  sys::SweepTables t = sys::tabulate_sweep(runs, records);
  const bool partial = stop != 0 || t.counts.missing > 0;
  t.md += "\nseeds " + seeds + ", git " + revision + (partial ? ", PARTIAL" : "") + "\n";
  apps::write_file_atomic(out / "runs.csv", t.runs_csv);
  apps::write_file_atomic(out / "sweep.csv", t.csv);
  apps::write_file_atomic(out / "sweep.md", t.md);
  meta["seeds"] = seeds;
  meta["partial"] = partial;
  meta["runs"] = t.counts.runs;
  meta["measured"] = t.counts.measured;
  meta["failed_to_run"] = t.counts.failed;
  meta["missing"] = t.counts.missing;
  meta["resumed"] = t.counts.resumed;
  meta["git_revision"] = revision;
  if (stop != 0) meta["stopped_by"] = sigabbrev_np(stop);
  apps::write_file_atomic(out / "sweep.json", meta.dump(2) + "\n");
  std::fputs(t.md.c_str(), stdout);
  if (stop != 0) return 128 + stop;
  if (t.counts.failed > 0) {
    std::fprintf(stderr, "tissueq: sweep: %zu run(s) failed to run (listed in %s)\n",
                 t.counts.failed, (out / "sweep.md").c_str());
    return 1;
  }
  return 0;
}

namespace {

int run_sweep(const SweepOptions& o) {
  if (o.scenes.empty()) throw UsageError("--scenes: required");
  if (o.out.empty()) throw UsageError("--out: required");
  if (o.slurm) return submit_slurm_sweep(o);
  if (o.jobs < 1 || o.jobs > 256) throw UsageError("--jobs: must be 1..256");
  sys::SweepSpec spec;
  spec.scenes = o.scenes;
  spec.seeds = value_or_throw(sys::parse_seeds(o.seeds), true);
  spec.baselines = !o.no_baselines;
  spec.out = o.out;
  const auto runs = value_or_throw(sys::plan_sweep(spec), true);
  apps::ensure_dir(o.out);
  install_sweep_stop_signals();
  apps::ProgressBar bar("sweep", runs.size());
  sys::SweepRunOptions ro = sweep_run_options(o.jobs);
  ro.on_done = [&bar](std::size_t done, std::size_t, const sys::SweepRun& r) {
    bar.update(done, r.label());
  };
  const auto records = value_or_throw(sys::run_sweep(runs, ro), false);
  bar.finish();
  const nlohmann::json meta = {{"scenes", o.scenes}, {"jobs", o.jobs}};
  return write_sweep_outputs(o.out, runs, records, meta, o.seeds, ro.revision, sweep_stop_signal());
}

}  // namespace

void register_sweep(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = root.add_subcommand(
      "sweep", "Train and test every (scene, seed) and the baselines; write a table");
  sub->add_option("--scenes", o->scenes, "scene files (YAML)")->check(CLI::ExistingFile);
  sub->add_option("--seeds", o->seeds, "seeds, e.g. 1-20 or 1,3,5-7")->capture_default_str();
  sub->add_option("--out", o->out, "output folder");
  sub->add_option("--jobs", o->jobs, "child processes at once")->capture_default_str();
  sub->add_flag("--no-baselines", o->no_baselines, "only the Q-learner");
  register_sweep_slurm(sub, reg, *o);
  reg.add(sub, [o] { return run_sweep(*o); });
}

}  // namespace tissueq::cli
