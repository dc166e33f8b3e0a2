#pragma once
// The `tissueq` command line: each command file registers its subcommand here.
// A runner returns the process exit code; it may throw std::exception (caught
// in main and printed as one line) or UsageError (exit code 2).
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tissueq::cli {

// A bad option value found after parsing: printed as one line, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Runner = std::function<int()>;

class Registry {
 public:
  void add(CLI::App* app, Runner run) { entries_.emplace_back(app, std::move(run)); }
  // The runner of the deepest parsed subcommand, or null.
  const Runner* selected() const;

 private:
  std::vector<std::pair<CLI::App*, Runner>> entries_;
};

// `tissueq bench ...`: the parent of every benchmark.
CLI::App* register_bench(CLI::App& root, Registry& reg);
void register_bench_loop(CLI::App& bench, Registry& reg);
// `tissueq render` (cmd_render.cpp) and `tissueq bench sim` (bench_sim.cpp).
void register_render(CLI::App& root, Registry& reg);
void register_bench_sim(CLI::App& bench, Registry& reg);
void register_bench_vision(CLI::App& bench, Registry& reg);
// `tissueq bench settle`: when the tissue is at rest in each action (bench_settle.cpp).
void register_bench_settle(CLI::App& bench, Registry& reg);
// `tissueq track ...`: the TTP tracker over video (apps/tissueq/cmd_track.cpp).
void register_track(CLI::App& root, Registry& reg);
void register_bench_learner(CLI::App& bench, Registry& reg);
// `tissueq train` / `tissueq test`: the closed loop on the simulated plant.
void register_train(CLI::App& root, Registry& reg);
void register_test(CLI::App& root, Registry& reg);
// `tissueq bench can`: the CAN arm against emulated drives (bench_can.cpp).
void register_bench_can(CLI::App& bench, Registry& reg);
// `tissueq baseline` (cmd_baseline.cpp) and `tissueq sweep` (cmd_sweep.cpp).
void register_baseline(CLI::App& root, Registry& reg);
void register_sweep(CLI::App& root, Registry& reg);
// `tissueq bench generalise`: methods over a scene set (bench_generalise.cpp).
void register_bench_generalise(CLI::App& bench, Registry& reg);
// `tissueq scenes generate`: generated scene sets (cmd_scenes.cpp).
void register_scenes(CLI::App& root, Registry& reg);
// `tissueq run --config F`: the controller in real time (cmd_run.cpp).
void register_run(CLI::App& root, Registry& reg);
// `tissueq can ...` (bus tools) and `tissueq can scan` (cmd_can_scan.cpp).
CLI::App* register_can(CLI::App& root, Registry& reg);
void register_can_scan(CLI::App& can, Registry& reg);

}  // namespace tissueq::cli
