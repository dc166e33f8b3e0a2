// `tissueq bench generalise --scenes DIR|F... --seeds S --out DIR [--jobs N]
// [--program BIN]`: the Q-learner, Broyden's servo and random actions on every
// scene with the same seeds (the sweep's runs, system/sweep.hpp, resumed from
// DIR like `tissueq sweep`), summarised by tissueq::system's generalise
// (system/generalise.hpp). This file parses, calls, draws the two plots and
// prints. Writes, as one transaction (apps::OutputDir, generalise.json last):
// generalise.json, generalise.md, failures.csv, failures.md,
// success_by_initial_error.png, success_by_obliquity.png (docs/reproduction.md
// "Generalisation benchmark"). Exit: 0 every run measured; 1 a run failed to
// run (counted apart, listed in failures.md); 128 + signal when stopped.
#include <chrono>
#include <cstdio>

#include "commands.hpp"
#include "sweep_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/output_dir.hpp"
#include "tissueq/apps/plot.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/system/generalise.hpp"

namespace tissueq::cli {

namespace {

namespace sys = tissueq::system;

struct GeneraliseOptions {
  std::vector<std::string> scenes;
  std::string seeds = "1";
  std::string out;
  int jobs = 2;
  std::string program;
};

// Success rate (%) per bin with runs, one line per method.
void write_success_plot(const std::vector<sys::MethodSummary>& sums, bool initial,
                        const std::string& title, const std::filesystem::path& path) {
  apps::Chart c;
  c.title = title;
  c.x_label =
      initial ? "initial image error (px), bin centre" : "camera obliquity (deg), bin centre";
  c.y_label = "success (%)";
  const int colours[3][3] = {{180, 90, 30}, {40, 160, 40}, {60, 60, 200}};
  std::size_t k = 0;
  for (const sys::MethodSummary& s : sums) {
    apps::Series line{sys::method_name(s.method), {}, {}};
    apps::Series dots{"", {}, {}};
    dots.style = apps::Series::Style::kPoints;
    for (const sys::SuccessBin& b : initial ? s.by_initial_error : s.by_obliquity) {
      if (b.n == 0) continue;
      line.x.push_back((b.lo + b.hi) / 2);
      line.y.push_back(100.0 * static_cast<double>(b.successes) / static_cast<double>(b.n));
    }
    dots.x = line.x;
    dots.y = line.y;
    const int* col = colours[k++ % 3];
    line.b = dots.b = col[0];
    line.g = dots.g = col[1];
    line.r = dots.r = col[2];
    c.series.push_back(line);
    c.series.push_back(dots);
  }
  c.width = 720;
  c.height = 405;
  apps::write_chart_png(c, path);
}

int run_generalise(const GeneraliseOptions& o) {
  if (o.scenes.empty()) throw UsageError("--scenes: required");
  if (o.out.empty()) throw UsageError("--out: required");
  if (o.jobs < 1 || o.jobs > 256) throw UsageError("--jobs: must be 1..256");
  sys::SweepSpec spec;
  spec.scenes = value_or_throw(sys::scene_files(o.scenes), true);
  spec.seeds = value_or_throw(sys::parse_seeds(o.seeds), true);
  spec.out = o.out;
  const auto runs = value_or_throw(sys::plan_sweep(spec), true);
  sys::SweepRunOptions ro = sweep_run_options(o.jobs);
  if (!o.program.empty()) {
    ro.program = o.program;
    ro.revision = value_or_throw(sys::program_revision(o.program), true);
  }
  apps::ensure_dir(o.out);
  install_sweep_stop_signals();
  apps::ProgressBar bar("generalise", runs.size());
  ro.on_done = [&bar](std::size_t done, std::size_t, const sys::SweepRun& r) {
    bar.update(done, r.label());
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto records = value_or_throw(sys::run_sweep(runs, ro), false);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();
  const int stop = sweep_stop_signal();

  const auto gruns = value_or_throw(sys::collect_generalise(runs, records), false);
  const auto sums = sys::summarise_generalise(gruns, sys::GeneraliseBins{});
  const std::string name = std::filesystem::path(o.out).filename().string();
  const std::string title = "generalise " + name + ", " + std::to_string(spec.scenes.size()) +
                            " scenes, seeds " + o.seeds + ", git " + ro.revision +
                            (stop != 0 ? ", PARTIAL" : "");
  sys::GeneraliseTables t = sys::generalise_tables(gruns, sums, title);
  std::size_t failed = 0, resumed = 0;
  for (const sys::RunRecord& r : records) {
    failed += r.outcome == sys::RunOutcome::failed ? 1 : 0;
    resumed += r.resumed ? 1 : 0;
  }
  nlohmann::json j = nlohmann::json::parse(t.json);
  j.update({{"scenes", spec.scenes.size()},
            {"seeds", o.seeds},
            {"jobs", o.jobs},
            {"program", ro.program},
            {"git_revision", ro.revision},
            {"resumed", resumed},
            {"wall_s", wall_s},
            {"partial", stop != 0}});
  apps::OutputDir od(o.out,
                     {"generalise.json", "generalise.md", "failures.csv", "failures.md",
                      "success_by_initial_error.png", "success_by_obliquity.png"},
                     "generalise.json");
  od.attempt_text("generalise.md", t.md);
  od.attempt_text("failures.csv", t.failures_csv);
  od.attempt_text("failures.md", t.failures_md);
  od.attempt("success_by_initial_error.png", [&](const std::filesystem::path& p) {
    write_success_plot(sums, true, "success by initial error, " + name, p);
  });
  od.attempt("success_by_obliquity.png", [&](const std::filesystem::path& p) {
    write_success_plot(sums, false, "success by camera obliquity, " + name, p);
  });
  od.attempt_text("generalise.json", j.dump(2) + "\n");
  od.commit(apps::OutputDir::Without::kAllOrNothing);
  std::fputs(t.md.c_str(), stdout);
  for (const std::string& f : od.failures()) std::fprintf(stderr, "tissueq: %s\n", f.c_str());
  if (stop != 0) return 128 + stop;
  if (!od.failures().empty()) return 1;
  if (failed > 0) {
    std::fprintf(stderr, "tissueq: bench generalise: %zu run(s) failed to run (listed in %s)\n",
                 failed, (std::filesystem::path(o.out) / "failures.md").c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void register_bench_generalise(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<GeneraliseOptions>();
  CLI::App* sub = bench.add_subcommand(
      "generalise", "Q-learner, Broyden and random over a scene set: success with intervals");
  sub->add_option("--scenes", o->scenes, "scene files (YAML) or folders of them");
  sub->add_option("--seeds", o->seeds, "seeds, e.g. 1 or 1-3")->capture_default_str();
  sub->add_option("--out", o->out, "output folder (the runs, then the tables)");
  sub->add_option("--jobs", o->jobs, "child processes at once")->capture_default_str();
  sub->add_option("--program", o->program,
                  "the children's binary (default this one; its --version revision keys resume)")
      ->check(CLI::ExistingFile);
  reg.add(sub, [o] { return run_generalise(*o); });
}

}  // namespace tissueq::cli
