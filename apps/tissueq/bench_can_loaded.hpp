#pragma once
// `tissueq bench can --background KIND`: the CAN cycle on the realtime executor
// under a run's background, in rounds alternating with cyclictest. The rounds
// and their JSON are shared (bench_can_loaded.cpp); the cycle is either the
// pure master against in-process drives (--in-process, bench_can_loaded.cpp)
// or CanArm over the socket against the drive emulator
// (bench_can_socket_loaded.cpp).
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tissueq/rt/cycle.hpp"
#include "tissueq/rt/latency_histogram.hpp"
#include "tissueq/system/background.hpp"

namespace tissueq::cli {

struct CanLoadedOptions {
  int cycles = 2000;  // per round of ours
  int period_us = 2000;
  int priority = 80;
  int rounds = 5;
  std::string background = "none";
  std::string config = "configs/sim-c1.yaml";
  std::string json;
  // The socket mode's bus: interface, emulator (empty: next to tissueq), misses tolerated.
  std::string iface = "vcan0";
  std::string emulator;
  int max_missed = 5;
  int heartbeat_timeout_ms = 500;
};

// One round's CAN cycle: what every loaded mode measures.
class LoadedCanTask : public rt::CycleTask {
 public:
  rt::LatencyHistogram master;       // the cycle's own calls (wall clock), ns
  rt::LatencyHistogram sync_jitter;  // |SYNC interval - period|, ns
  std::uint64_t failed_cycles = 0;   // cycles whose read or write was not ok
};

// The rounds: make_task() (not timed; may start the bus up), the executor at
// o.period_us for o.cycles under `bg`, after_round(task) (not timed; may shut
// the bus down), then cyclictest for as long; o.rounds times. Returns the
// report's common fields with "mode" and the cycle's figures under
// `cycle_key`. Throws std::runtime_error if the executor cannot run.
nlohmann::json run_loaded_rounds(const CanLoadedOptions& o, system::Background& bg,
                                 const std::function<std::unique_ptr<LoadedCanTask>()>& make_task,
                                 const std::function<void(LoadedCanTask&)>& after_round,
                                 const char* mode, const char* cycle_key);

// The background of `o` (none: without a configuration), not started.
std::unique_ptr<system::Background> make_background(const CanLoadedOptions& o);

// Prints the report and writes it to o.json (atomically) when set.
void emit_report(const CanLoadedOptions& o, const nlohmann::json& j);

// --in-process: the pure master against in-process drives; prints the JSON.
int run_can_loaded(const CanLoadedOptions& o);
// The socket mode: CanArm over o.iface against the drive emulator, the SYNC
// period from the kernel receive stamps on a second socket; prints the JSON.
// 0; 1 when a round ended in a fail-safe stop (named in the JSON).
int run_can_socket_loaded(const CanLoadedOptions& o);

}  // namespace tissueq::cli
