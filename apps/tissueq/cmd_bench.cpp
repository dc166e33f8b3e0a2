#include "commands.hpp"

namespace tissueq::cli {

CLI::App* register_bench(CLI::App& root, Registry&) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks; each prints its figures as JSON");
  bench->require_subcommand(1);
  return bench;
}

}  // namespace tissueq::cli
