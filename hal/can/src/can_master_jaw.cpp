// CanMaster: the jaw axes (jaw.hpp, issue 16). After the CiA 402 enable the
// jaws close on a CSP ramp (phase kJawClose, still start-up: the first episode
// waits for it); in fail-safe and through the shutdown a closed jaw keeps
// Operation enabled at its closed target (it is never quick-stopped or
// disabled: the tissue is not dropped); only begin_shutdown() after a clean
// run with jaw.open_at_end ramps it open, and then it is shut down with the rest.
#include <cmath>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
// Rounded, within int32 (a huge speed is one whole-travel step per SYNC).
std::int32_t counts_of(double units, double counts_per_unit) noexcept {
  const double c = std::round(units * counts_per_unit);
  if (!(c < 2147483647.0)) return 2147483647;
  return c > -2147483647.0 ? static_cast<std::int32_t>(c) : -2147483647;
}
}  // namespace

int CanMaster::jaw_grasper(std::size_t axis) const noexcept {
  for (int g = 0; g < rt::kGraspers; ++g)
    if (kin_.jaw_axis(g) == static_cast<int>(axis)) return g;
  return -1;
}

bool CanMaster::jaw_kept(std::size_t axis) const noexcept {
  const int g = jaw_grasper(axis);
  if (g < 0) return false;
  const JawPhase p = jaw_[static_cast<std::size_t>(g)].phase();
  return p == JawPhase::kClosing || p == JawPhase::kClosed;
}

double CanMaster::jaw_position(int grasper) const noexcept {
  const int a = kin_.jaw_axis(grasper);
  if (a < 0) return 0.0;
  const auto ax = static_cast<std::size_t>(a);
  return to_metres(cfg_.axes[ax], sup_[ax].feedback().position_actual);
}

// Ramp step per SYNC and the reached tolerance, in each jaw axis' counts.
void CanMaster::configure_jaws() noexcept {
  const double period_s = static_cast<double>(cfg_.period_us) * 1e-6;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = kin_.jaw_axis(g);
    if (a < 0) continue;
    const AxisConfig& ax = cfg_.axes[static_cast<std::size_t>(a)];
    const auto gi = static_cast<std::size_t>(g);
    jaw_step_[gi] = counts_of(cfg_.jaw.speed * period_s, ax.counts_per_m);
    if (jaw_step_[gi] < 1) jaw_step_[gi] = 1;
    jaw_tol_[gi] = counts_of(cfg_.jaw.tolerance, ax.counts_per_m);
  }
}

// From step_enable, every axis enabled: jaws present -> kJawClose, else kRunning.
void CanMaster::begin_jaw_close(std::uint64_t now_us) noexcept {
  bool any = false;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = kin_.jaw_axis(g);
    if (a < 0) continue;
    any = true;
    const auto ax = static_cast<std::size_t>(a);
    std::int32_t goal = 0;
    (void)to_counts(cfg_.axes[ax], cfg_.jaw.closed, goal);  // validate() checked the travel
    jaw_[static_cast<std::size_t>(g)].start(hold_[ax]);
    jaw_[static_cast<std::size_t>(g)].move_to(goal, true);
  }
  phase_ = any ? Phase::kJawClose : Phase::kRunning;
  jaw_deadline_us_ = now_us + cfg_.jaw.close_timeout_us;
}

std::int32_t CanMaster::jaw_target(std::size_t axis, std::int32_t actual) noexcept {
  const int g = jaw_grasper(axis);
  if (g < 0) return hold_[axis];
  const auto gi = static_cast<std::size_t>(g);
  return jaw_[gi].step(actual, jaw_step_[gi], jaw_tol_[gi]);
}

// One period of a jaw move (close at start-up, open at shutdown): every
// positioning axis holds (enable operation, target = hold_), the jaws step
// their ramps, then SYNC. true: no jaw is moving any more.
bool CanMaster::queue_jaw_cycle(fi::Outbox& out) noexcept {
  bool done = true;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    const std::int32_t t = jaw_target(a, sup_[a].feedback().position_actual);
    if (jaw_grasper(a) >= 0 && jaw_[static_cast<std::size_t>(jaw_grasper(a))].moving())
      done = false;
    fi::CanFrame f;
    if (fi::encode_csp_rpdo(rx_layout_[a], fi::controlword::kEnableOperation, t, f) ==
        fi::Result::kOk)
      out.push(f);
  }
  sync(out);
  return done;
}

int CanMaster::first_moving_jaw() const noexcept {
  for (int g = 0; g < rt::kGraspers; ++g)
    if (jaw_[static_cast<std::size_t>(g)].moving()) return kin_.jaw_axis(g);
  return 0;
}

void CanMaster::step_jaw_close(std::uint64_t now_us, fi::Outbox& out) noexcept {
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::AxisSupervisor& s = sup_[a];
    const fi::AxisHealth h = s.end_cycle(now_us);
    if (h != fi::AxisHealth::kOk) {
      fail("start-up: jaw close: drive lost (heartbeat, EMCY, fault or TPDOs)", a,
           rt::Reason::kDeviceFault);
      return;
    }
    if (s.missed_in_a_row() == 0 && s.state() != fi::DriveState::kOperationEnabled) {
      fail("start-up: jaw close: drive left operation enabled", a, rt::Reason::kDeviceFault);
      return;
    }
  }
  if (queue_jaw_cycle(out)) {
    phase_ = Phase::kRunning;  // closed: the first episode may start
    return;
  }
  if (now_us > jaw_deadline_us_)
    fail("start-up: jaw close: arm.jaw.closed not reached within arm.jaw.close_timeout_s",
         static_cast<std::size_t>(first_moving_jaw()), rt::Reason::kTimeout);
}

// begin_shutdown(): open the jaws first only after a clean run (kRunning, no
// fault) with jaw.open_at_end and every jaw closed.
bool CanMaster::begin_jaw_open(std::uint64_t now_us) noexcept {
  if (!cfg_.jaw.open_at_end || phase_ != Phase::kRunning || fault_.reason != rt::Reason::kNone)
    return false;
  bool any = false;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = kin_.jaw_axis(g);
    if (a < 0) continue;
    if (jaw_[static_cast<std::size_t>(g)].phase() != JawPhase::kClosed) return false;
    any = true;
  }
  if (!any) return false;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = kin_.jaw_axis(g);
    if (a < 0) continue;
    std::int32_t goal = 0;
    (void)to_counts(cfg_.axes[static_cast<std::size_t>(a)], cfg_.jaw.open, goal);
    jaw_[static_cast<std::size_t>(g)].move_to(goal, false);
  }
  jaw_open_commanded_ = true;
  jaw_deadline_us_ = now_us + cfg_.jaw.close_timeout_us;
  return true;
}

// Shutdown stage "jaw open": true once open (the usual stages follow).
bool CanMaster::step_jaw_open(std::uint64_t now_us, fi::Outbox& out) noexcept {
  for (std::size_t a = 0; a < n_axes(); ++a) (void)sup_[a].end_cycle(now_us);
  if (queue_jaw_cycle(out)) return true;
  if (now_us > jaw_deadline_us_)
    fail("shutdown: jaw open: arm.jaw.open not reached within arm.jaw.close_timeout_s",
         static_cast<std::size_t>(first_moving_jaw()), rt::Reason::kTimeout);
  return false;
}

}  // namespace tissueq::hal_can
