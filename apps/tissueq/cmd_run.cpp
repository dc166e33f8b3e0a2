// `tissueq run --config F [--out DIR] [--policy P] [--can-log FILE] [--seconds S]`
// (docs/run.md): options, then system::System does the bring-up; this prints the
// bus load and the start line scripts wait for, draws the progress bar and
// writes the outputs (run_report.cpp: exit 0 / 1 / 3 fail-safe / 4 shutdown).
#include <cstdio>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"
#include "run_report.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/system/system.hpp"

namespace tissueq::cli {

namespace {

struct RunOptions {
  std::string config;
  std::string out = "tissueq-run";
  system::SystemOptions sys;
  std::string resume;  // folder whose checkpoint.bin to continue from (train mode)
  bool quiet = false;
};

// The start line, what the drives are, the progress bar.
struct Console final : system::SystemObserver {
  Console(const system::System& s, const char* a)
      : bar("run " + s.scene().name, s.decision_budget()), arm(a) {}
  void started(double startup_s, std::int64_t period_ns) override {
    std::printf("run: %s arm enabled in %.2f s; running at %lld us\n", arm, startup_s,
                static_cast<long long>(period_ns / 1000));
    std::fflush(stdout);
  }
  void drives(const std::vector<std::string>& per_axis) override {
    for (const std::string& d : per_axis) std::fprintf(stderr, "run: arm %s\n", d.c_str());
  }
  void progress(std::size_t decisions, std::uint64_t) override { bar.update(decisions); }
  void stopped() override { bar.finish(); }
  // Before the first checkpoint lands in --out, the old run's summary goes.
  void checkpointing(int) override {
    if (out != nullptr) out->invalidate();
  }
  apps::ProgressBar bar;
  const char* arm;
  apps::OutputDir* out = nullptr;
};

int run_run(const RunOptions& o) {
  const system::RunConfig cfg = system::load_run_config(o.config);
  const bool can = cfg.arm.backend == system::ArmBackend::kCan;
  if (cfg.policy.mode == system::PolicyMode::kGreedy && o.sys.policy.empty() &&
      cfg.policy.file.empty())
    throw UsageError("--policy: mode greedy needs a policy (--policy or policy.file in " +
                     o.config + ")");
  if (!o.sys.can_log.empty() && !can)
    throw UsageError("--can-log: only with arm backend can (" + o.config + " has sim)");
  if (can) print_can_bus_load(cfg);
  apps::OutputDir out(o.out, {"summary.json", "run.csv", "policy.json", "reward.png", "error.png"});
  system::SystemOptions so = o.sys;
  const bool train = cfg.policy.mode == system::PolicyMode::kTrain;
  if (!o.resume.empty() && !train)
    throw UsageError("--resume: only with policy.mode train (" + o.config + ")");
  if (train) so.checkpoint = (out.dir() / "checkpoint.bin").string();
  if (!o.resume.empty()) so.resume = (std::filesystem::path(o.resume) / "checkpoint.bin").string();
  so.binary_id = git_revision();
  system::System sys(cfg, so);
  Console console(sys, to_string(cfg.arm.backend));
  console.out = &out;
  system::System::install_stop_handler(sys);  // SIGINT, SIGTERM: sys.request_stop()
  return write_run_outputs(sys.run(&console), out, o.quiet);
}

}  // namespace

void register_run(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = root.add_subcommand(
      "run", "Run the controller in real time on the arm and camera a configuration names");
  sub->add_option("--config", o->config, "run configuration (YAML, see docs/run.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output folder (default tissueq-run)");
  sub->add_option("--policy", o->sys.policy, "policy.json to execute (overrides policy.file)")
      ->check(CLI::ExistingFile);
  sub->add_option("--can-log", o->sys.can_log, "arm can: every CAN frame, can-utils log format");
  sub->add_option("--seconds", o->sys.seconds,
                  "stop after this many seconds of running (partial; default: no limit)")
      ->check(number_in(0, 1e9));
  sub->add_option("--resume", o->resume,
                  "train mode: continue from DIR/checkpoint.bin (same config and scene)")
      ->check(CLI::ExistingDirectory);
  sub->add_flag("--quiet", o->quiet, "no closing line");
  reg.add(sub, [o] { return run_run(*o); });
}

}  // namespace tissueq::cli
