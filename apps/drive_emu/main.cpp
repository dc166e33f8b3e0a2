// tissueq-drive-emu: CiA 402 servo drives (the drive side of the firmware_if
// contract) on a SocketCAN interface. A thin I/O loop around firmware_if::Drive:
// receive a frame (kernel SO_TIMESTAMP), hand it to every drive, send what they
// answer, run their timers. Stops on SIGINT/SIGTERM or after --seconds.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "../tissueq/commands.hpp"
#include "../tissueq/option_checks.hpp"
#include "options.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/socketcan.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
constexpr int kMaxBacklog = 256;  // frames taken in one go before the timers run
void on_signal(int) {
  g_stop = 1;
}

namespace fi = tissueq::firmware_if;

// One stderr line per EMCY a drive sends (fault or reset), with its CLOCK_REALTIME
// time and the drive's state after it: what HIL tests and a person at the bench
// read to see why and when a drive stopped.
void log_emcy(const fi::CanFrame& f, const std::vector<fi::Drive>& drives) {
  fi::Emcy e;
  if (fi::classify(f).kind != fi::FrameKind::kEmcy || fi::decode_emcy(f, e) != fi::Result::kOk)
    return;
  const char* state = "unknown";
  for (const fi::Drive& d : drives)
    if (d.node() == e.node) state = fi::to_string(d.state());
  const std::uint64_t t = fi::realtime_us();
  std::fprintf(stderr,
               "tissueq-drive-emu: (%llu.%06llu) node %u EMCY 0x%04X register 0x%02X state %s\n",
               static_cast<unsigned long long>(t / 1000000u),
               static_cast<unsigned long long>(t % 1000000u), static_cast<unsigned>(e.node),
               static_cast<unsigned>(e.code), static_cast<unsigned>(e.error_register), state);
}

int run(const std::string& iface, const std::vector<std::uint8_t>& nodes,
        const std::map<std::uint8_t, fi::FaultPlan>& plans,
        const std::map<std::uint8_t, fi::Personality>& profiles, const fi::DriveConfig& base,
        double seconds) {
  fi::SocketCan bus;
  if (!bus.open(iface.c_str())) throw std::runtime_error("--iface " + iface + ": " + bus.error());
  std::vector<fi::Drive> drives;
  drives.reserve(nodes.size());
  for (std::uint8_t n : nodes) {
    fi::DriveConfig c = base;
    c.node = n;
    c.personality = profiles.at(n);
    drives.emplace_back(c);
    drives.back().set_faults(plans.at(n));
  }
  fi::Outbox out;
  std::uint64_t dropped = 0;
  auto flush = [&]() {
    for (std::size_t i = 0; i < out.size(); ++i) {
      log_emcy(out[i], drives);
      if (bus.send(out[i])) continue;
      // A full transmit queue is what a saturated bus looks like: drop, count.
      if (bus.last_errno() != ENOBUFS)
        throw std::runtime_error(std::string("send: ") + bus.error());
      ++dropped;
    }
    out.clear();
  };
  const std::uint64_t start = fi::realtime_us();
  for (fi::Drive& d : drives) d.power_on(start, out);
  flush();
  std::string who;
  for (const fi::Drive& d : drives)
    who += (who.empty() ? "" : ", ") + std::to_string(d.node()) + ":" +
           fi::to_string(profiles.at(d.node()));
  std::fprintf(stderr, "tissueq-drive-emu: %zu drive(s) on %s ready (%s)\n", drives.size(),
               iface.c_str(), who.c_str());
  const std::uint64_t end = seconds > 0 ? start + static_cast<std::uint64_t>(seconds * 1e6) : 0;
  while (g_stop == 0) {
    std::uint64_t now = fi::realtime_us();
    if (end != 0 && now >= end) break;
    std::uint64_t next = now + 100000;  // wake at least every 100 ms for signals
    for (const fi::Drive& d : drives) next = std::min(next, d.next_deadline_us());
    const int wait = next > now ? static_cast<int>(next - now) : 0;
    fi::CanFrame f;
    std::uint64_t stamp = 0;
    int r = bus.receive(f, stamp, wait);
    if (r < 0) throw std::runtime_error(std::string("receive: ") + bus.error());
    if (r == 1) {
      // Take the whole backlog before the timers run: after a stall of this
      // process the queue holds frames stamped long ago, and running the
      // heartbeat consumer between them would see the master's heartbeat as
      // late when a newer one is already queued (bounded: kMaxBacklog).
      for (int k = 1; r == 1; ++k) {
        for (fi::Drive& d : drives) d.on_frame(f, stamp, out);
        flush();
        r = k < kMaxBacklog ? bus.receive(f, stamp, 0) : 0;
      }
      if (r < 0) throw std::runtime_error(std::string("receive: ") + bus.error());
    }
    now = fi::realtime_us();
    for (fi::Drive& d : drives) d.on_tick(now, out);
    flush();
  }
  if (dropped != 0) {
    std::fprintf(stderr, "tissueq-drive-emu: %llu frame(s) dropped, transmit queue full\n",
                 static_cast<unsigned long long>(dropped));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using tissueq::cli::UsageError;
  CLI::App app{"tissueq-drive-emu: CiA 402 CSP servo drives on a SocketCAN bus"};
  std::string iface;
  std::string nodes_text = "1-4";
  std::vector<std::string> faults;
  std::vector<std::string> profile_specs;
  fi::DriveConfig base;
  base.heartbeat_ms = 100;
  double seconds = 0;
  app.add_option("--iface", iface, "SocketCAN interface (e.g. vcan0)")->required();
  app.add_option("--nodes", nodes_text, "node ids: 1-4, 1,3 ...")->capture_default_str();
  app.add_option("--fault", faults,
                 "inject a fault (repeatable): heartbeat-stop:N[:SYNCS], emcy:N:CODE[:SYNCS], "
                 "sdo-abort:N[:INDEX[:CODE]], drop-tpdo:N:K[:SYNCS], delay-tpdo:N:US, malformed:N, "
                 "fault-at-start:N:CODE");
  app.add_option("--profile", profile_specs,
                 "drive personality (repeatable): NAME for every node, or N:NAME[,N:NAME...]; "
                 "names: " +
                     tissueq::drive_emu::personality_names() + " (default full)");
  namespace cli = tissueq::cli;
  app.add_option("--heartbeat-ms", base.heartbeat_ms, "power-on heartbeat period 0x1017 (0 = off)")
      ->check(cli::integer_in(0, 0xFFFF))
      ->capture_default_str();
  app.add_option("--position", base.initial_position, "initial position, counts")
      ->check(cli::integer_in(INT32_MIN, INT32_MAX))
      ->capture_default_str();
  app.add_option("--max-speed", base.max_speed, "0x6080 counts/s")
      ->check(cli::integer_in(1, UINT32_MAX))
      ->capture_default_str();
  app.add_option("--max-accel", base.max_acceleration, "0x60C5 counts/s^2")
      ->check(cli::integer_in(1, UINT32_MAX))
      ->capture_default_str();
  app.add_option("--seconds", seconds, "exit after this long (0 = until SIGTERM)")
      ->check(cli::number_in(0, 1e9, false))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return tissueq::cli::parse_error_exit(app, e, "tissueq-drive-emu");
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const std::vector<std::uint8_t> nodes = tissueq::drive_emu::parse_nodes(nodes_text);
    std::map<std::uint8_t, fi::FaultPlan> plans;
    for (std::uint8_t n : nodes) plans[n] = fi::FaultPlan{};
    for (const std::string& s : faults) tissueq::drive_emu::apply_fault(s, plans);
    std::map<std::uint8_t, fi::Personality> profiles;
    for (std::uint8_t n : nodes) profiles[n] = fi::Personality::kFull;
    for (const std::string& s : profile_specs) tissueq::drive_emu::apply_profile(s, profiles);
    return run(iface, nodes, plans, profiles, base, seconds);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tissueq-drive-emu: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tissueq-drive-emu: %s\n", e.what());
    return 1;
  }
}
