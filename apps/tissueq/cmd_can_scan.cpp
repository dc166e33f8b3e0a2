// `tissueq can scan --iface IF [--nodes 1-127] [--config F] [--json F]
// [--timeout-ms N] [--probe-timeout-ms N] [--listen-ms N]`: the commissioning
// scan. The thin, non-real-time SocketCAN shell of hal_can::BusScanner (which
// holds every decision); with --config, hal_can::judge says node by node
// whether `tissueq run` will start with that configuration.
//
// Exit: 0 scan done (and, with --config, every configured node will start);
// 3 scan done but `tissueq run` would refuse the config (why: stdout, one line
// per node); 1 error (the interface cannot be opened, a send fails, the config
// cannot be read); 2 bad options.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "can_scan_output.hpp"
#include "commands.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/firmware_if/socketcan.hpp"
#include "tissueq/system/run_config.hpp"

namespace tissueq::cli {

namespace {

struct ScanCli {
  std::string iface;
  std::string nodes = "1-127";
  std::string config;
  std::string json;
  int timeout_ms = 100;
  int probe_timeout_ms = 50;
  int listen_ms = 300;
};

std::uint64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

int node_number(const std::string& s) {
  std::size_t used = 0;
  int v = -1;
  try {
    v = std::stoi(s, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || v < 1 || v > 127)
    throw UsageError("--nodes: '" + s + "' is not a node id 1..127");
  return v;
}

// "1-127", "1,3,5-7" into the scanner's node set.
void parse_nodes(const std::string& text, hal_can::ScanOptions& o) {
  std::size_t start = 0;
  bool any = false;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = part.find('-');
    const int a = node_number(dash == std::string::npos ? part : part.substr(0, dash));
    const int b = dash == std::string::npos ? a : node_number(part.substr(dash + 1));
    if (b < a) throw UsageError("--nodes: range '" + part + "' runs backwards");
    for (int n = a; n <= b; ++n) o.nodes[static_cast<std::size_t>(n)] = true;
    any = true;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!any) throw UsageError("--nodes: no node given");
}

hal_can::ScanOptions scan_options(const ScanCli& c) {
  if (c.iface.empty()) throw UsageError("--iface: required");
  for (auto [v, name] : {std::pair{c.timeout_ms, "--timeout-ms"},
                         std::pair{c.probe_timeout_ms, "--probe-timeout-ms"}})
    if (v < 1 || v > 10000) throw UsageError(std::string(name) + ": expected 1..10000 ms");
  if (c.listen_ms < 0 || c.listen_ms > 60000) throw UsageError("--listen-ms: expected 0..60000");
  hal_can::ScanOptions o;
  parse_nodes(c.nodes, o);
  o.sdo_timeout_us = static_cast<std::uint32_t>(c.timeout_ms) * 1000u;
  o.probe_timeout_us = static_cast<std::uint32_t>(c.probe_timeout_ms) * 1000u;
  o.listen_us = static_cast<std::uint32_t>(c.listen_ms) * 1000u;
  return o;
}

// CAN_RAW on `iface`, receiving only what the scan reads: heartbeats / boot-ups
// (0x700..), SDO responses (0x580..) and EMCYs (0x080..).
void open_bus(firmware_if::SocketCan& bus, const std::string& iface) {
  if (!bus.open(iface.c_str())) throw std::runtime_error("can scan: " + iface + ": " + bus.error());
  const can_filter filters[] = {{0x700, 0x780 | CAN_EFF_FLAG | CAN_RTR_FLAG},
                                {0x580, 0x780 | CAN_EFF_FLAG | CAN_RTR_FLAG},
                                {0x080, 0x780 | CAN_EFF_FLAG | CAN_RTR_FLAG}};
  if (::setsockopt(bus.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof filters) < 0)
    throw std::runtime_error("can scan: " + iface + ": setsockopt(CAN_RAW_FILTER) failed");
}

// Sends, riding out a full transmit queue (ENOBUFS) for up to 100 ms.
void send_all(firmware_if::SocketCan& bus, const firmware_if::Outbox& out,
              const std::string& iface) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    int tries = 0;
    while (!bus.send(out[i])) {
      if ((bus.last_errno() != ENOBUFS && bus.last_errno() != EAGAIN) || ++tries > 100)
        throw std::runtime_error("can scan: " + iface + ": " + bus.error());
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
}

void run_bus(hal_can::BusScanner& scan, firmware_if::SocketCan& bus, const std::string& iface) {
  const std::uint64_t start = mono_us();
  scan.begin(start);
  while (scan.phase() != hal_can::BusScanner::Phase::kDone) {
    firmware_if::CanFrame f;
    std::uint64_t stamp = 0;
    int r = bus.receive(f, stamp, 1000);
    while (r == 1) {
      scan.on_frame(f, mono_us());
      r = bus.receive(f, stamp, 0);
    }
    if (r < 0) throw std::runtime_error("can scan: " + iface + ": " + bus.error());
    firmware_if::Outbox out;
    scan.step(mono_us(), out);
    send_all(bus, out, iface);
    // Bounded by the plan (each read times out); this only guards a bug.
    if (mono_us() - start > 600000000ull) throw std::runtime_error("can scan: did not finish");
  }
}

int run_scan(const ScanCli& c) {
  const hal_can::ScanOptions opt = scan_options(c);
  std::unique_ptr<system::RunConfig> cfg;
  if (!c.config.empty()) {
    cfg =
        std::make_unique<system::RunConfig>(system::load_run_config(c.config));  // throws one line
    if (cfg->arm.backend != system::ArmBackend::kCan)
      throw UsageError("--config: " + c.config + " has arm backend sim: nothing to check on a bus");
  }
  auto scan = std::make_unique<hal_can::BusScanner>();  // 258 KiB (sizeof): not on the stack
  if (!scan->configure(opt)) throw UsageError("scan options out of range");
  firmware_if::SocketCan bus;
  open_bus(bus, c.iface);
  run_bus(*scan, bus, c.iface);
  std::printf("%s: %zu node(s) found, %zu probed without answer\n", c.iface.c_str(), scan->found(),
              scan->silent());
  for (std::size_t i = 0; i < scan->found(); ++i)
    std::printf("\n%s", scan_table(scan->report(i)).c_str());
  std::unique_ptr<hal_can::ScanVerdict> verdict;
  if (cfg) {
    hal_can::ScanPlan plan;
    plan.arm = cfg->arm.can;  // with arm.axes[].expect, checked only where set
    verdict = std::make_unique<hal_can::ScanVerdict>();
    hal_can::judge(*scan, plan, *verdict);
    std::printf("\n%s", verdict_text(*verdict, c.config).c_str());
    if (cfg->arm.iface != c.iface)
      std::printf("  (the config names iface %s; this scan was on %s)\n", cfg->arm.iface.c_str(),
                  c.iface.c_str());
  }
  std::fflush(stdout);
  if (!c.json.empty())
    apps::write_file_atomic(c.json,
                            scan_json(*scan, c.iface, verdict.get(), c.config).dump(2) + "\n");
  if (verdict && !verdict->will_start) {
    std::fprintf(stderr, "tissueq: can scan: tissueq run will not start with %s (see above)\n",
                 c.config.c_str());
    return 3;
  }
  return 0;
}

}  // namespace

CLI::App* register_can(CLI::App& root, Registry& /*reg*/) {
  CLI::App* can = root.add_subcommand("can", "CANopen bus tools (commissioning)");
  can->require_subcommand(1);
  return can;
}

void register_can_scan(CLI::App& can, Registry& reg) {
  auto o = std::make_shared<ScanCli>();
  CLI::App* sub = can.add_subcommand(
      "scan", "find the CANopen nodes on a bus, read identity, modes, heartbeat and PDO objects");
  sub->add_option("--iface", o->iface, "SocketCAN interface (e.g. can0, vcan0)")->required();
  sub->add_option("--nodes", o->nodes, "node ids to probe: 1-127, or a list 1,3,5-7")
      ->capture_default_str();
  sub->add_option("--config", o->config, "a tissueq run config: will `tissueq run` start?");
  sub->add_option("--json", o->json, "also write the scan as JSON to this file");
  sub->add_option("--timeout-ms", o->timeout_ms, "SDO timeout of each read of a found node")
      ->capture_default_str();
  sub->add_option("--probe-timeout-ms", o->probe_timeout_ms,
                  "SDO timeout of the 0x1000 probe of a node not heard")
      ->capture_default_str();
  sub->add_option("--listen-ms", o->listen_ms, "listen for boot-ups and heartbeats first")
      ->capture_default_str();
  reg.add(sub, [o] { return run_scan(*o); });
}

}  // namespace tissueq::cli
