#pragma once
// Helpers of the interop tests: a Rig of drives with given personalities, a
// target ramp, cycles until fail-safe, the quick stop checked by the layouts
// the master chose.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "rig.hpp"

namespace tissueq::hal_can::test {

using Personalities = std::array<fi::Personality, 4>;

inline Personalities all(fi::Personality p) {
  return {p, p, p, p};
}

inline std::unique_ptr<Rig> make_rig(const Personalities& p) {
  auto r = std::make_unique<Rig>(std::array<std::int32_t, 4>{1000, -2000, 3000, 0}, p);
  r->cfg.allow_sync_only = true;  // minimal and write-only-mode have no 0x60C2
  return r;
}

// Ramps every axis by `step` counts per cycle for `n` cycles, then holds 40
// cycles. Returns false on any non-ok read or write; `worst_lag` is the largest
// |target - drive position| seen after each cycle.
inline bool ramp(Rig& r, hal::ArmState& st, std::int32_t step, int n, std::int32_t& worst_lag) {
  hal::ArmCommand c = r.hold(st);
  worst_lag = 0;
  std::array<std::int32_t, 4> target{};
  for (std::size_t a = 0; a < 4; ++a) target[a] = r.drives[a].position();
  for (int i = 0; i < n + 40; ++i) {
    if (i < n)
      for (std::size_t a = 0; a < 4; ++a) target[a] += step;
    for (int g = 0; g < 2; ++g) {
      c.position_m[static_cast<std::size_t>(g)].x = target[2 * g] * 1e-6;
      c.position_m[static_cast<std::size_t>(g)].y = target[2 * g + 1] * 1e-6;
    }
    rt::Status w;
    if (!r.cycle(c, st, &w).is_ok() || !w.is_ok()) return false;
    for (std::size_t a = 0; a < 4; ++a) {
      const std::int32_t lag = std::abs(target[a] - r.drives[a].position());
      if (lag > worst_lag) worst_lag = lag;
    }
  }
  for (std::size_t a = 0; a < 4; ++a)
    if (r.drives[a].position() != target[a]) return false;
  return true;
}

// Cycles (holding) until read_cycle is fail-safe, at most `max`; the cycle
// count (max + 1 if never). Checks the quick stop left in that cycle, on each
// axis' command PDO as the master mapped it.
inline int until_fail_safe(Rig& r, hal::ArmState& st, int max) {
  const hal::ArmCommand hold = r.hold(st);
  for (int i = 1; i <= max; ++i) {
    r.bus.tick(r.cfg.period_us);
    if (r.each_period) r.each_period();
    r.feed();
    fi::Outbox tx;
    const rt::Status s = r.m.read_cycle(r.bus.now_us, st, tx);
    if (s.is_fail_safe()) {
      EXPECT_GE(tx.size(), 5u);
      for (std::size_t a = 0; a < 4 && a < tx.size(); ++a) {
        const fi::PdoLayout& l = r.m.command_layout(a);
        EXPECT_EQ(tx[a].id, l.cob_id);
        const fi::PdoEntry* cw = fi::find_entry(l, fi::od::kControlword, 0, 2);
        EXPECT_NE(cw, nullptr);
        if (cw != nullptr) {
          EXPECT_EQ(fi::get_u16(tx[a].data + cw->offset), 0x0002u);
        }
      }
      r.send(tx);
      return i;
    }
    r.send(tx);
    fi::Outbox o;
    (void)r.m.write_cycle(hold, o);
    r.send(o);
  }
  return max + 1;
}

}  // namespace tissueq::hal_can::test
