#pragma once
// `tissueq bench can --in-process --background KIND` (bench_can_loaded.cpp).
#include <string>

namespace tissueq::cli {

struct CanLoadedOptions {
  int cycles = 2000;  // per round of ours
  int period_us = 2000;
  int priority = 80;
  int rounds = 5;
  std::string background = "none";
  std::string config = "configs/sim-c1.yaml";
  std::string json;
};

// Alternating rounds: the in-process CAN cycle on the realtime executor, then
// cyclictest at the same period, under the background; prints the JSON.
int run_can_loaded(const CanLoadedOptions& o);

}  // namespace tissueq::cli
