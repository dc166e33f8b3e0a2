// `tissueq bench can`: the CAN arm's cycle against four emulated drives on a
// SocketCAN interface (vcan0; in the qemu VM where the kernel has no CAN).
//   cycle_cpu_us      CPU time (CLOCK_THREAD_CPUTIME_ID) of CanArm::read + write
//                     in one servo cycle: the controller side of the bus
//   sync_to_last_tpdo_us  kernel receive stamps (SO_TIMESTAMP, on a second
//                     socket) from our SYNC to the last of the four TPDO1 it asked for
// With --in-process: no socket; the pure CanMaster against four in-process
// firmware_if::Drive, timing only the master's on_frame + read_cycle +
// write_cycle (the controller-side decision work, without system calls).
// With --background KIND: the cycle on the realtime executor under a run's
// background, alternating with cyclictest (bench_can_loaded.hpp), in either mode.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_can_loaded.hpp"
#include "bench_can_rig.hpp"
#include "commands.hpp"
#include "in_process_bus.hpp"
#include "option_checks.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/socketcan.hpp"
#include "tissueq/hal_can/can_arm.hpp"
#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::cli {
namespace {

namespace fi = tissueq::firmware_if;

struct CanBenchOptions {
  std::string iface = "vcan0";
  std::string emulator;  // default: tissueq-drive-emu next to this program
  int cycles = 2000;
  int period_us = 2000;
  int max_missed = 5;
  int heartbeat_timeout_ms = 500;
  bool in_process = false;
  std::string json;
  std::string background;  // set: the loaded bench (bench_can_loaded.hpp)
  std::string config = "configs/sim-c1.yaml";
  int rounds = 5;
  int priority = 80;
};

std::uint64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

nlohmann::json quantiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  };
  return {{"n", v.size()}, {"p50", q(0.5)}, {"p99", q(0.99)}, {"max", v.back()}};
}

int run_in_process(const CanBenchOptions& o) {
  InProcessBus bus;
  hal_can::CanArmConfig cfg;
  cfg.period_us = static_cast<std::uint32_t>(o.period_us);
  hal_can::CanMaster m;
  start_in_process(bus, m, cfg);
  hal::ArmState st;
  hal::ArmCommand cmd;
  std::vector<double> cpu_us;
  cpu_us.reserve(static_cast<std::size_t>(o.cycles));
  for (int i = 0; i < o.cycles + 1; ++i) {
    if (i > 0) bus.tick(cfg.period_us);
    const std::uint64_t c0 = thread_cpu_ns();
    for (const fi::CanFrame& f : bus.rx) m.on_frame(f, bus.now_us);
    fi::Outbox tx;
    const rt::Status r = m.read_cycle(bus.now_us, st, tx);
    if (i == 0) cmd.position_m = st.position_m;
    fi::Outbox out;
    const rt::Status w = m.write_cycle(cmd, out);
    const std::uint64_t c1 = thread_cpu_ns();
    if (!r || !w)
      throw std::runtime_error(std::string("bench can: cycle ") + std::to_string(i) + ": " +
                               rt::to_string(r.reason));
    if (i > 0) cpu_us.push_back(static_cast<double>(c1 - c0) / 1000.0);
    bus.rx.clear();
    bus.send(tx);  // the master heartbeat, when due
    bus.send(out);
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  nlohmann::json j = {{"bench", "can"},
                      {"mode", "in_process"},
                      {"host", host},
                      {"drives", 4},
                      {"period_us", o.period_us},
                      {"cycles", cpu_us.size()},
                      {"master_cycle_cpu_us", quantiles(cpu_us)}};
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

// SYNC-to-last-TPDO times as a second socket on the bus sees them: from each
// SYNC to the fourth TPDO after it (cycles without all four are not counted).
struct SyncSniffer {
  fi::SocketCan sock;
  std::vector<double> sync_to_last_us;
  std::uint64_t sync_stamp = 0;
  std::uint64_t last_tpdo = 0;
  int tpdos = 0;

  void drain() {
    fi::CanFrame f;
    std::uint64_t t = 0;
    while (sock.receive(f, t, 0) == 1) {
      if (f.id == fi::cob::kSync && (f.flags & fi::frame_flag::kError) == 0) {
        if (sync_stamp != 0 && tpdos == 4)
          sync_to_last_us.push_back(double(last_tpdo - sync_stamp));
        sync_stamp = t;
        tpdos = 0;
      } else if (f.id > fi::cob::kTpdo1 && f.id <= fi::cob::kTpdo1 + 4 && sync_stamp != 0) {
        ++tpdos;
        last_tpdo = t;
      }
    }
  }
};

struct CycleFigures {
  std::vector<double> cpu_us;
  int missing = 0;
  std::string stop_reason;  // non-empty: a fail-safe ended the loop
};

// o.cycles + 1 servo cycles (the first one only takes the hold position) on
// the wall clock at the configured period.
CycleFigures run_cycles(hal_can::CanArm& arm, const CanBenchOptions& o, std::uint32_t period_us,
                        SyncSniffer& sniff) {
  CycleFigures fig;
  fig.cpu_us.reserve(static_cast<std::size_t>(o.cycles));
  sniff.sync_to_last_us.reserve(static_cast<std::size_t>(o.cycles));
  hal::ArmState st;
  hal::ArmCommand cmd;
  std::uint64_t next = hal_can::CanArm::now_us();
  for (int i = 0; i < o.cycles + 1; ++i) {
    next += period_us;
    timespec ts{static_cast<time_t>(next / 1000000u), static_cast<long>((next % 1000000u) * 1000u)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const std::uint64_t c0 = thread_cpu_ns();
    const rt::Status r = arm.read(st);
    if (i == 0) cmd.position_m = st.position_m;  // hold where the axes are
    const rt::Status w = arm.write(cmd);
    const std::uint64_t c1 = thread_cpu_ns();
    if (r.is_fail_safe() || w.is_fail_safe()) {
      char buf[192];
      arm.master().describe_fault(buf, sizeof buf);
      fig.stop_reason = buf;
      break;
    }
    if (!r) ++fig.missing;
    if (i > 0) fig.cpu_us.push_back(static_cast<double>(c1 - c0) / 1000.0);
    sniff.drain();
  }
  return fig;
}

int run_can(const CanBenchOptions& o) {
  if (o.cycles < 10) throw UsageError("--cycles: must be >= 10");
  if (o.period_us < 250) throw UsageError("--period-us: must be >= 250");
  if (o.max_missed < 0 || o.max_missed > 100) throw UsageError("--max-missed: 0..100");
  if (!o.background.empty()) {
    const CanLoadedOptions lo{
        o.cycles, o.period_us, o.priority, o.rounds,     o.background,          o.config,
        o.json,   o.iface,     o.emulator, o.max_missed, o.heartbeat_timeout_ms};
    return o.in_process ? run_can_loaded(lo) : run_can_socket_loaded(lo);
  }
  if (o.in_process) return run_in_process(o);
  SyncSniffer sniff;
  if (!sniff.sock.open(o.iface.c_str()))
    throw std::runtime_error("bench can: --iface " + o.iface + ": " + sniff.sock.error());
  Child child(emulator_argv(o.emulator, o.iface));
  const hal_can::CanArmConfig cfg =
      bench_arm_config(o.period_us, o.max_missed, o.heartbeat_timeout_ms);
  hal_can::CanArm arm;
  if (!arm.configure(o.iface.c_str(), cfg))
    throw std::runtime_error(std::string("bench can: ") + arm.last_error());
  const rt::Status en = arm.enable();
  if (!en)
    throw std::runtime_error(std::string("bench can: start-up: ") + rt::to_string(en.reason) +
                             ": " + arm.last_error());
  const CycleFigures fig = run_cycles(arm, o, cfg.period_us, sniff);
  const rt::Status off = arm.disable();
  if (!fig.stop_reason.empty())
    throw std::runtime_error("bench can: fail-safe after " + std::to_string(fig.cpu_us.size()) +
                             " cycles: " + fig.stop_reason);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const auto& c = arm.master().counters();
  nlohmann::json j = {
      {"bench", "can"},
      {"iface", o.iface},
      {"host", host},
      {"in_vm", std::getenv("TISSUEQ_IN_VM") != nullptr},
      {"drives", 4},
      {"period_us", o.period_us},
      {"cycles", fig.cpu_us.size()},
      {"cycle_cpu_us", quantiles(fig.cpu_us)},
      {"sync_to_last_tpdo_us", quantiles(sniff.sync_to_last_us)},
      {"cycles_with_missing_feedback", fig.missing},
      {"unknown_frames", c.unknown_frames},
      {"malformed_frames", c.malformed},
      {"back_pressure", c.back_pressure},
      {"rx_queue_dropped", c.rx_queue_dropped},
      {"rx_buffer_bytes", arm.receive_buffer_bytes()},
      {"shutdown_acknowledged", off.is_ok()},
  };
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return off.is_ok() ? 0 : 1;
}

}  // namespace

void register_bench_can(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<CanBenchOptions>();
  CLI::App* sub =
      bench.add_subcommand("can", "CAN arm cycle CPU time and SYNC-to-last-TPDO with the emulator");
  sub->add_option("--iface", o->iface, "SocketCAN interface")->capture_default_str();
  sub->add_option("--emulator", o->emulator, "drive emulator (default: next to tissueq)");
  sub->add_option("--cycles", o->cycles, "servo cycles measured")->capture_default_str();
  sub->add_option("--period-us", o->period_us, "servo period")->capture_default_str();
  sub->add_option("--max-missed", o->max_missed, "TPDO misses tolerated in a row")
      ->capture_default_str();
  sub->add_option("--heartbeat-timeout-ms", o->heartbeat_timeout_ms,
                  "heartbeat timeout both ways (the drives' and their consumer of ours)")
      ->check(integer_in(50, 60000))
      ->capture_default_str();
  sub->add_flag("--in-process", o->in_process,
                "no socket: the pure master against in-process drives (master CPU time only)");
  sub->add_option("--json", o->json, "also write the figures to this file");
  sub->add_option("--background", o->background,
                  "the cycle on the realtime executor under this much of `tissueq run` (none, "
                  "sim, vision, all), alternating with cyclictest (socket or --in-process)")
      ->check(CLI::IsMember({"none", "sim", "vision", "all"}));
  sub->add_option("--config", o->config, "--background's run configuration")->capture_default_str();
  sub->add_option("--rounds", o->rounds, "--background: rounds of each side")
      ->check(integer_in(1, 100))
      ->capture_default_str();
  sub->add_option("--priority", o->priority, "--background: SCHED_FIFO priority")
      ->check(integer_in(0, 99))
      ->capture_default_str();
  reg.add(sub, [o] { return run_can(*o); });
}

}  // namespace tissueq::cli
