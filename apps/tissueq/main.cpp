// tissueq: train, test, render, track, run and benchmark the controller.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "option_checks.hpp"
#include "run_output.hpp"

namespace tissueq::cli {

const Runner* Registry::selected() const {
  const Runner* best = nullptr;
  int best_depth = -1;
  for (const auto& [app, run] : entries_) {
    if (!app->parsed()) continue;
    int depth = 0;
    for (const CLI::App* p = app; p->get_parent() != nullptr; p = p->get_parent()) ++depth;
    if (depth > best_depth) {
      best = &run;
      best_depth = depth;
    }
  }
  return best;
}

}  // namespace tissueq::cli

int main(int argc, char** argv) {
  using namespace tissueq::cli;
  CLI::App app{"tissueq: model-free learning of deformable tissue manipulation"};
  app.require_subcommand(1);
  // "tissueq 0.1.0 git <rev>": the revision is what a sweep's records keep
  // (bench generalise --program reads it to resume another binary's runs).
  app.set_version_flag("--version", "tissueq 0.1.0 git " + git_revision());
  Registry reg;
  CLI::App* bench = register_bench(app, reg);
  register_bench_loop(*bench, reg);
  register_bench_sim(*bench, reg);
  register_bench_settle(*bench, reg);
  register_render(app, reg);
  register_bench_vision(*bench, reg);
  register_track(app, reg);
  register_bench_learner(*bench, reg);
  register_bench_generalise(*bench, reg);
  register_train(app, reg);
  register_test(app, reg);
  register_bench_can(*bench, reg);
  register_baseline(app, reg);
  register_sweep(app, reg);
  register_scenes(app, reg);
  register_run(app, reg);
  CLI::App* can = register_can(app, reg);
  register_can_scan(*can, reg);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_error_exit(app, e, "tissueq");
  }
  const Runner* run = reg.selected();
  if (run == nullptr) {
    std::fprintf(stderr, "tissueq: no command given (see --help)\n");
    return 2;
  }
  try {
    return (*run)();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tissueq: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tissueq: %s\n", e.what());
    return 1;
  }
}
