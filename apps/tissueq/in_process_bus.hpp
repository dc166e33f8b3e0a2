#pragma once
// `tissueq bench can --in-process`'s bus (bench_can.cpp, bench_can_loaded.cpp):
// the pure CanMaster against four in-process firmware_if::Drive, no socket.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::cli {

namespace fi = tissueq::firmware_if;

// Four in-process drives; frames a drive sends go to the master's queue and the
// other drives (heartbeats), as the loopback bus of the unit tests.
struct InProcessBus {
  std::array<fi::Drive, 4> drives{fi::Drive{{1}}, fi::Drive{{2}}, fi::Drive{{3}}, fi::Drive{{4}}};
  std::vector<fi::CanFrame> rx;
  std::uint64_t now_us = 0;
  void deliver(const fi::Outbox& o, const fi::Drive* from) {
    for (std::size_t i = 0; i < o.size(); ++i) {
      rx.push_back(o[i]);
      for (fi::Drive& d : drives) {
        if (&d == from) continue;
        fi::Outbox ignore;
        d.on_frame(o[i], now_us, ignore);
      }
    }
  }
  void send(const fi::Outbox& o) {
    for (std::size_t i = 0; i < o.size(); ++i)
      for (fi::Drive& d : drives) {
        fi::Outbox out;
        d.on_frame(o[i], now_us, out);
        deliver(out, &d);
      }
  }
  void tick(std::uint64_t us) {
    now_us += us;
    for (fi::Drive& d : drives) {
      fi::Outbox out;
      d.on_tick(now_us, out);
      deliver(out, &d);
    }
  }
};

// Powers the drives on and runs the master's start-up to kRunning (bus time,
// not wall time). Throws UsageError for a period 0x60C2 cannot hold,
// std::runtime_error when the start-up fails. rx gets 4096 frames reserved.
inline void start_in_process(InProcessBus& bus, hal_can::CanMaster& m,
                             const hal_can::CanArmConfig& cfg) {
  bus.rx.reserve(4096);
  if (!m.configure(cfg)) throw UsageError("--period-us: not representable in 0x60C2");
  for (fi::Drive& d : bus.drives) {
    fi::Outbox out;
    d.power_on(0, out);
    bus.deliver(out, &d);
  }
  m.begin_startup(0);
  for (int i = 0; i < 100000 && m.phase() != hal_can::CanMaster::Phase::kRunning; ++i) {
    for (const fi::CanFrame& f : bus.rx) m.on_frame(f, bus.now_us);
    bus.rx.clear();
    fi::Outbox out;
    if (m.step(bus.now_us, out) == hal_can::CanMaster::Phase::kFailed)
      throw std::runtime_error(std::string("bench can: start-up: ") + m.failure_text());
    bus.send(out);
    bus.tick(cfg.period_us);
  }
}

}  // namespace tissueq::cli
