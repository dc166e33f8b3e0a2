#pragma once
// CanMaster against in-process firmware_if::Drive (four, or any count up to
// hal::kMaxAxes: Rig(std::vector)) on the loopback bus.
// One period: the drives' time advances, the master takes what they sent,
// then steps (start-up) or runs read_cycle + write_cycle, and its frames go out.
#include <array>
#include <functional>
#include <vector>

#include "../firmware_if/loopback.hpp"
#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can::test {

namespace fi = tissueq::firmware_if;

struct Rig {
  std::vector<fi::Drive> drives;  // reserved: the bus keeps pointers to them
  fi::test::Loopback bus;
  CanMaster m;
  CanArmConfig cfg;
  std::function<void()> each_period;  // test hook (fault injection)

  static fi::DriveConfig drive(std::uint8_t node, std::int32_t pos, fi::Personality p) {
    fi::DriveConfig c;
    c.node = node;
    c.initial_position = pos;
    c.personality = p;
    return c;
  }
  explicit Rig(std::array<std::int32_t, 4> initial = {1000, -2000, 3000, 0},
               std::array<fi::Personality, 4> p = {fi::Personality::kFull, fi::Personality::kFull,
                                                   fi::Personality::kFull, fi::Personality::kFull})
      : Rig(std::vector<std::int32_t>(initial.begin(), initial.end()),
            std::vector<fi::Personality>(p.begin(), p.end())) {}
  // Drives on nodes 1..initial.size() at those positions (kFull past the end of
  // `p`); cfg.axis_count is set to the count, the kinematics left to the test.
  Rig(const std::vector<std::int32_t>& initial, std::vector<fi::Personality> p) {
    drives.reserve(initial.size());
    p.resize(initial.size(), fi::Personality::kFull);
    for (std::size_t a = 0; a < initial.size(); ++a)
      drives.emplace_back(drive(static_cast<std::uint8_t>(a + 1), initial[a], p[a]));
    cfg.axis_count = static_cast<int>(initial.size());
    bus.rx.reserve(4096);
    for (auto& d : drives) bus.drives.push_back(&d);
  }
  void power_on() {
    for (auto& d : drives) {
      fi::Outbox o;
      d.power_on(bus.now_us, o);
      for (std::size_t i = 0; i < o.size(); ++i) bus.deliver(o[i], &d);
    }
  }
  void feed() {
    for (const fi::CanFrame& f : bus.rx) m.on_frame(f, bus.now_us);
    bus.rx.clear();
  }
  // Every frame the master sent, with the bus time (when `record` is set).
  struct Sent {
    std::uint64_t t_us;
    fi::CanFrame frame;
  };
  bool record = false;
  std::vector<Sent> sent;
  void send(const fi::Outbox& o) {
    for (std::size_t i = 0; i < o.size(); ++i) {
      if (record) sent.push_back({bus.now_us, o[i]});
      bus.send(o[i]);
    }
  }
  // Start-up to kRunning or kFailed (or `max_periods`); the final phase.
  CanMaster::Phase startup(int max_periods = 20000) {
    if (!m.configure(cfg)) return CanMaster::Phase::kFailed;
    power_on();
    m.begin_startup(bus.now_us);
    return run(max_periods, CanMaster::Phase::kRunning);
  }
  CanMaster::Phase shutdown(int max_periods = 5000) {
    m.begin_shutdown(bus.now_us);
    return run(max_periods, CanMaster::Phase::kOff);
  }
  int periods = 0;  // periods the last startup() / shutdown() / run() took
  CanMaster::Phase run(int max_periods, CanMaster::Phase goal) {
    periods = 0;
    for (int i = 0; i < max_periods; ++i) {
      ++periods;
      if (each_period) each_period();
      feed();
      fi::Outbox o;
      const CanMaster::Phase p = m.step(bus.now_us, o);
      send(o);
      if (p == goal || p == CanMaster::Phase::kFailed) return p;
      bus.tick(cfg.period_us);
    }
    return m.phase();
  }
  // One servo cycle: read the last SYNC's TPDOs, send `cmd`. Returns read's status.
  rt::Status cycle(const hal::ArmCommand& cmd, hal::ArmState& st, rt::Status* wrote = nullptr) {
    bus.tick(cfg.period_us);
    if (each_period) each_period();
    feed();
    fi::Outbox tx;
    const rt::Status r = m.read_cycle(bus.now_us, st, tx);
    send(tx);
    fi::Outbox o;
    const rt::Status w = m.write_cycle(cmd, o);
    send(o);
    if (wrote != nullptr) *wrote = w;
    return r;
  }
  // The first cycle after start-up: the enable's last TPDOs are fresh, no tick.
  rt::Status first(hal::ArmState& st) {
    fi::Outbox tx;
    const rt::Status r = m.read_cycle(bus.now_us, st, tx);
    send(tx);
    fi::Outbox o;
    (void)m.write_cycle(hold(st), o);
    send(o);
    return r;
  }
  // The command that holds every axis where the master last saw it.
  hal::ArmCommand hold(const hal::ArmState& st) const {
    hal::ArmCommand c;
    c.position_m = st.position_m;
    return c;
  }
};

}  // namespace tissueq::hal_can::test
