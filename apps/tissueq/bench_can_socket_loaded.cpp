// `tissueq bench can --background none|sim|vision|all` (socket mode): each
// round starts CanArm up over the interface against the drive emulator (not
// timed), runs its read() + write() as a CycleTask on the realtime executor at
// the servo period under the background, then shuts the drives down; rounds
// alternate with cyclictest (run_loaded_rounds, bench_can_loaded.cpp).
//
// The SYNC period as seen on the bus: the kernel receive stamps (SO_TIMESTAMP)
// of our SYNC frames on a second socket filtered to COB-id 0x080, drained
// (non-blocking, a few frames at most) at the end of each cycle. The stamp is
// taken when the frame passes the interface, so a preemption of our thread
// between its write and any stamp of its own is not taken for bus jitter, and
// a SYNC the kernel delayed is; the frame log's send stamps (CLOCK_REALTIME
// after write() returned) would measure our thread instead.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/mman.h>
#include <sys/socket.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_can_loaded.hpp"
#include "bench_can_rig.hpp"
#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/socketcan.hpp"
#include "tissueq/hal_can/can_arm.hpp"
#include "tissueq/rt/clock.hpp"

namespace tissueq::cli {
namespace {

namespace fi = tissueq::firmware_if;

// What the rounds of the socket mode counted beside the shared figures.
struct SocketTotals {
  std::uint64_t missing_feedback = 0;  // read() not ok, not fail-safe
  std::uint64_t rx_queue_dropped = 0;  // the arm's socket (SO_RXQ_OVFL)
  std::uint64_t back_pressure = 0;
  int rx_buffer_bytes = -1;
  std::vector<std::string> fail_safe_stops;  // "round N: reason"
  std::vector<std::string> shutdown_errors;
};

class SocketCanTask final : public LoadedCanTask {
 public:
  SocketCanTask(const CanLoadedOptions& o, fi::SocketCan& sniffer, system::Background& bg)
      : period_us_(static_cast<std::uint64_t>(o.period_us)),
        cycles_(static_cast<std::uint64_t>(o.cycles)),
        sniffer_(sniffer),
        bg_(bg) {
    if (!arm.configure(o.iface.c_str(),
                       bench_arm_config(o.period_us, o.max_missed, o.heartbeat_timeout_ms)))
      throw std::runtime_error(std::string("bench can: ") + arm.last_error());
    const rt::Status en = arm.enable();
    if (!en)
      throw std::runtime_error(std::string("bench can: start-up: ") + rt::to_string(en.reason) +
                               ": " + arm.last_error());
    fi::CanFrame f;
    std::uint64_t t = 0;
    while (sniffer_.receive(f, t, 0) == 1) {  // the start-up's SYNCs are not the cycle's
    }
  }

  rt::CycleOutcome cycle(const rt::CycleContext& ctx) noexcept override {
    const std::int64_t t0 = rt::MonotonicClock::read_ns();
    const rt::Status r = arm.read(st_);
    if (ctx.index == 0) cmd_.position_m = st_.position_m;  // hold where the axes are
    const rt::Status w = arm.write(cmd_);
    master.record(rt::MonotonicClock::read_ns() - t0);
    if (r.is_fail_safe() || w.is_fail_safe()) {
      stopped = true;
      return rt::CycleOutcome::kDeactivate;
    }
    if (!r) ++missing;
    if (!r || !w) ++failed_cycles;
    take_syncs();
    bg_.cycle_io(ctx.now_ns);
    return ctx.index + 1 >= cycles_ ? rt::CycleOutcome::kFinished : rt::CycleOutcome::kContinue;
  }

  hal_can::CanArm arm;
  std::uint64_t missing = 0;
  bool stopped = false;  // a fail-safe ended the round

 private:
  // The SYNCs the kernel stamped since the last cycle (one, normally).
  void take_syncs() noexcept {
    fi::CanFrame f;
    std::uint64_t t = 0;
    for (int i = 0; i < 4 && sniffer_.receive(f, t, 0) == 1; ++i) {
      if (last_ != 0) {
        const std::int64_t d =
            static_cast<std::int64_t>(t - last_) - static_cast<std::int64_t>(period_us_);
        sync_jitter.record((d < 0 ? -d : d) * 1000);
      }
      last_ = t;
    }
  }

  std::uint64_t period_us_;
  std::uint64_t cycles_;
  fi::SocketCan& sniffer_;
  system::Background& bg_;
  hal::ArmState st_;
  hal::ArmCommand cmd_;
  std::uint64_t last_ = 0;
};

// A second socket on the bus that receives our SYNCs only, non-blocking.
void open_sync_sniffer(fi::SocketCan& s, const std::string& iface) {
  if (!s.open(iface.c_str()))
    throw std::runtime_error("bench can: --iface " + iface + ": " + s.error());
  const can_filter only_sync{fi::cob::kSync, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  if (::setsockopt(s.fd(), SOL_CAN_RAW, CAN_RAW_FILTER, &only_sync, sizeof only_sync) < 0)
    throw std::runtime_error("bench can: --iface " + iface + ": setsockopt(CAN_RAW_FILTER)");
}

void end_round(SocketCanTask& task, SocketTotals& s, int round) {
  const hal_can::BusCounters& c = task.arm.master().counters();
  s.missing_feedback += task.missing;
  s.rx_queue_dropped += c.rx_queue_dropped;
  s.back_pressure += c.back_pressure;
  s.rx_buffer_bytes = task.arm.receive_buffer_bytes();
  if (task.stopped) {
    char buf[192];
    task.arm.master().describe_fault(buf, sizeof buf);
    s.fail_safe_stops.push_back("round " + std::to_string(round) + ": " + buf);
  }
  if (!task.arm.disable())
    s.shutdown_errors.push_back("round " + std::to_string(round) + ": " + task.arm.last_error());
}

}  // namespace

int run_can_socket_loaded(const CanLoadedOptions& o) {
  fi::SocketCan sniffer;
  open_sync_sniffer(sniffer, o.iface);  // before the background: no vcan fails at once
  Child emulator(emulator_argv(o.emulator, o.iface));
  const auto bg = make_background(o);
  // The executor locks memory before its first cycle; the first time, that
  // faults the whole process in (the background's OSMesa too), which in the VM
  // took longer than the drives' heartbeat timeout between the start-up and
  // the first cycle: lock it before the first start-up (a refusal shows in the
  // executor's grants).
  (void)::mlockall(MCL_CURRENT | MCL_FUTURE);
  SocketTotals s;
  int round = 0;
  nlohmann::json j = run_loaded_rounds(
      o, *bg, [&] { return std::make_unique<SocketCanTask>(o, sniffer, *bg); },
      [&](LoadedCanTask& t) { end_round(static_cast<SocketCanTask&>(t), s, round++); },
      "socket_loaded", "arm_cycle_us");
  j["iface"] = o.iface;
  j["in_vm"] = std::getenv("TISSUEQ_IN_VM") != nullptr;
  j["sync_stamps"] = "kernel receive stamps (SO_TIMESTAMP) of the SYNCs on a second socket";
  j["cycles_with_missing_feedback"] = s.missing_feedback;
  j["rx_queue_dropped"] = s.rx_queue_dropped;
  j["sync_socket_rx_queue_dropped"] = sniffer.rx_dropped();
  j["rx_buffer_bytes"] = s.rx_buffer_bytes;
  j["back_pressure"] = s.back_pressure;
  j["fail_safe_stops"] = s.fail_safe_stops;
  j["shutdown_errors"] = s.shutdown_errors;
  emit_report(o, j);
  return s.fail_safe_stops.empty() && s.shutdown_errors.empty() ? 0 : 1;
}

}  // namespace tissueq::cli
