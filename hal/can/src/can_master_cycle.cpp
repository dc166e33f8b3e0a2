// CanMaster: the servo cycle (feedback, faults, setpoints), quick stop and shutdown.
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
bool faulted(fi::DriveState s) noexcept {
  return s == fi::DriveState::kFault || s == fi::DriveState::kFaultReactionActive;
}
rt::Reason reason_of(fi::AxisHealth h) noexcept {
  switch (h) {
    case fi::AxisHealth::kEmcy:
    case fi::AxisHealth::kDriveFault:
      return rt::Reason::kDeviceFault;
    case fi::AxisHealth::kHeartbeatLost:
      return rt::Reason::kHeartbeatLost;
    case fi::AxisHealth::kMissingFeedback:
      return rt::Reason::kMissingFeedback;
    case fi::AxisHealth::kOk:
      break;
  }
  return rt::Reason::kNone;
}
}  // namespace

void CanMaster::sync(fi::Outbox& out) noexcept {
  fi::CanFrame f;
  if (fi::encode_sync({}, f) == fi::Result::kOk) out.push(f);
}

void CanMaster::queue_all(std::uint16_t controlword, fi::Outbox& out) noexcept {
  for (std::size_t a = 0; a < n_axes(); ++a) {
    // A closed jaw keeps enable operation at its closed target: its grip holds.
    const bool keep = jaw_kept(a);
    const std::int32_t target =
        keep ? jaw_[static_cast<std::size_t>(jaw_grasper(a))].target() : hold_[a];
    fi::CanFrame f;
    if (fi::encode_csp_rpdo(rx_layout_[a], keep ? fi::controlword::kEnableOperation : controlword,
                            target, f) == fi::Result::kOk)
      out.push(f);
  }
  sync(out);
}

void CanMaster::latch(rt::Reason r, std::size_t axis, std::uint64_t now_us) noexcept {
  if (fault_.reason != rt::Reason::kNone) return;  // the first fault is the one that counts
  fault_.reason = r;
  fault_.time_us = now_us;
  if (r == rt::Reason::kBusOff) {
    fault_.node = 0;
    return;
  }
  const fi::AxisSupervisor& s = sup_[axis];
  fault_.node = cfg_.axes[axis].node;
  fault_.statusword = s.has_feedback() ? s.feedback().statusword : 0;
  fault_.state = s.has_feedback() ? s.state() : fi::DriveState::kUnknown;
  fault_.emcy_code = last_emcy_[axis];
}

rt::Status CanMaster::read_cycle(std::uint64_t now_us, hal::ArmState& out,
                                 fi::Outbox& tx) noexcept {
  if (phase_ != Phase::kRunning && phase_ != Phase::kFailSafe)
    return rt::Status::error(rt::Reason::kNotEnabled);
  const rt::Status s = evaluate(now_us, out, tx);
  produce_heartbeat(now_us, tx);  // after a quick stop: the stop goes first on the bus
  return s;
}

rt::Status CanMaster::evaluate(std::uint64_t now_us, hal::ArmState& out, fi::Outbox& tx) noexcept {
  rt::Status st = rt::Status::ok();
  const bool was_running = phase_ == Phase::kRunning;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::AxisSupervisor& s = sup_[a];
    const fi::AxisHealth h = s.end_cycle(now_us);
    const bool fresh = s.missed_in_a_row() == 0;
    if (s.missed_in_a_row() > counters_.worst_missed_tpdo)
      counters_.worst_missed_tpdo = s.missed_in_a_row();
    const std::uint16_t sw = s.feedback().statusword;
    const fi::DriveState ds = s.state();
    hal::AxisState& ax = out.axes[a];
    ax.enabled = ds == fi::DriveState::kOperationEnabled;
    ax.fault = faulted(ds);
    ax.following_error = (sw & fi::statusword::kFollowingError) != 0;
    ax.feedback_fresh = fresh;
    ax.device_word = sw;
    if (fresh) hold_[a] = s.feedback().position_actual;
    rt::Reason r = reason_of(h);
    if (r == rt::Reason::kNone && fresh) {
      if (ax.following_error)
        r = rt::Reason::kFollowingError;
      else if (!ax.enabled)
        r = rt::Reason::kDeviceFault;  // left Operation enabled without an EMCY
    }
    if (r != rt::Reason::kNone) {
      // Once stopping, drives leaving Operation enabled is the stop, not a fault.
      if (was_running) latch(r, a, now_us);
      st = rt::worst(st, rt::Status::fail_safe(r));
    } else if (!fresh) {
      st = rt::worst(st, rt::Status::error(rt::Reason::kMissingFeedback));
    }
  }
  if (bus_fault_) {
    if (was_running) latch(rt::Reason::kBusOff, 0, now_us);
    st = rt::worst(st, rt::Status::fail_safe(rt::Reason::kBusOff));
  }
  kinematics::Joints q{};
  for (std::size_t a = 0; a < n_axes(); ++a) q.q[a] = to_metres(cfg_.axes[a], hold_[a]);
  kin_.forward(q, out.position_m);
  out.axis_count = cfg_.axis_count;
  out.has_joints = kin_.mode() != kinematics::Mode::kCartesian;
  if (out.has_joints) out.joints = q.q;
  out.stamp_ns = static_cast<std::int64_t>(now_us) * 1000;
  if (phase_ == Phase::kFailSafe) {
    // Already stopping: keep reporting, and keep saying why.
    return rt::Status::fail_safe(fault_.reason != rt::Reason::kNone ? fault_.reason
                                                                    : rt::Reason::kFaultLatched);
  }
  if (st.is_fail_safe() && was_running) {
    phase_ = Phase::kFailSafe;
    queue_all(fi::controlword::kQuickStop, tx);  // the stop leaves in this very cycle
    return rt::Status::fail_safe(fault_.reason);
  }
  return st;
}

rt::Status CanMaster::write_cycle(const hal::ArmCommand& cmd, fi::Outbox& out) noexcept {
  if (phase_ == Phase::kFailSafe) {
    queue_all(fi::controlword::kQuickStop, out);
    return rt::Status::fail_safe(fault_.reason != rt::Reason::kNone ? fault_.reason
                                                                    : rt::Reason::kFaultLatched);
  }
  if (phase_ != Phase::kRunning) return rt::Status::error(rt::Reason::kNotEnabled);
  kinematics::Joints q{};
  refusal_ = kin_.inverse(cmd.position_m, q);
  if (refusal_) return rt::Status::error(rt::Reason::kJointLimit);  // nothing queued
  std::array<std::int32_t, hal::kMaxAxes> counts{};
  for (std::size_t a = 0; a < n_axes(); ++a) {
    if (kin_.role(static_cast<int>(a)) == kinematics::AxisRole::kJaw) {
      counts[a] = jaw_target(a, hold_[a]);  // its ramp: closed (held) while running
      continue;
    }
    const rt::Status s = to_counts(cfg_.axes[a], q.q[a], counts[a]);
    if (!s) return s;  // nothing queued: the drives keep their last target
  }
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::CanFrame f;
    if (fi::encode_csp_rpdo(rx_layout_[a], fi::controlword::kEnableOperation, counts[a], f) ==
        fi::Result::kOk)
      out.push(f);
  }
  sync(out);
  return rt::Status::ok();
}

rt::Status CanMaster::quick_stop(fi::Outbox& out) noexcept {
  queue_all(fi::controlword::kQuickStop, out);
  if (phase_ == Phase::kRunning || phase_ == Phase::kEnable) phase_ = Phase::kFailSafe;
  return rt::Status::ok();
}

void CanMaster::begin_shutdown(std::uint64_t now_us) noexcept {
  jaw_opening_ = begin_jaw_open(now_us);  // a clean run with jaw.open_at_end
  phase_ = Phase::kShutdown;
  shutdown_stage_ = 0;
  preop_sent_ = false;
  phase_start_us_ = now_us;
  deadline_us_ = now_us + cfg_.shutdown_timeout_us;
  if (jaw_opening_) deadline_us_ += cfg_.jaw.close_timeout_us;
}

// Stage 0: quick stop until no drive is Operation enabled; stage 1: disable
// voltage until every drive is Switch on disabled (or Fault: no power either);
// stage 2 (master heartbeat on): 0x1016:1 = 0 on every drive, so that the
// master going silent after a clean shutdown is no heartbeat event; stage 3:
// NMT pre-operational until every heartbeat says so. A jaw the run did not
// open (jaw_kept) is left out of stages 0 and 1: it stays Operation enabled at
// its closed target, its heartbeat consumer is cleared in stage 2 like the
// others' (so that it keeps holding after the master is gone) and it stays
// enabled in pre-operational (the emulator does; a real drive needs 0x6007
// abort connection option 0, no action). With jaw.open_at_end after a clean
// run the jaws open first (step_jaw_open), then every axis goes through the stages.
void CanMaster::step_shutdown(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (jaw_opening_) {  // the jaws open first; then the stages below, every axis
    if (step_jaw_open(now_us, out)) {
      jaw_opening_ = false;
      phase_start_us_ = now_us;
    }
    return;
  }
  int pending = -1;
  if (shutdown_stage_ < 2) {
    for (std::size_t a = 0; a < n_axes(); ++a) {
      (void)sup_[a].end_cycle(now_us);
      if (jaw_kept(a)) continue;  // a closed jaw stays enabled (its grip holds)
      const fi::DriveState s = sup_[a].state();
      const bool fresh = sup_[a].missed_in_a_row() == 0;
      const bool acked = shutdown_stage_ == 0
                             ? fresh && s != fi::DriveState::kOperationEnabled
                             : fresh && (s == fi::DriveState::kSwitchOnDisabled || faulted(s));
      if (!acked && pending < 0) pending = static_cast<int>(a);
    }
    if (pending < 0 && now_us > phase_start_us_) {
      ++shutdown_stage_;
      if (shutdown_stage_ == 2) {
        consumer_off_sent_.fill(false);
        for (auto& c : sdo_) c.reset();
        if (cfg_.master_heartbeat_ms == 0) shutdown_stage_ = 3;
      }
    }
  }
  if (shutdown_stage_ == 2) {
    if (step_consumer_off(now_us, out)) {
      shutdown_stage_ = 3;
    } else if (phase_ == Phase::kFailed) {
      return;
    } else {
      for (std::size_t a = 0; a < n_axes() && pending < 0; ++a)
        if (interop_[a].consumer_heartbeat && sdo_[a].state() != fi::SdoClient::State::kDone)
          pending = static_cast<int>(a);
    }
  }
  if (shutdown_stage_ == 3) {
    if (!preop_sent_) {
      preop_sent_ = true;
      for (std::size_t a = 0; a < n_axes(); ++a) {
        fi::CanFrame f;
        if (fi::encode_nmt({fi::NmtCommand::kEnterPreOperational, cfg_.axes[a].node}, f) ==
            fi::Result::kOk)
          out.push(f);
      }
      return;
    }
    for (std::size_t a = 0; a < n_axes(); ++a)
      if (sup_[a].heartbeat().state() != fi::NmtState::kPreOperational && pending < 0)
        pending = static_cast<int>(a);
    if (pending < 0) {
      phase_ = Phase::kOff;
      return;
    }
  }
  if (now_us > deadline_us_) {
    static constexpr const char* kWhat[4] = {
        "shutdown: quick stop not acknowledged", "shutdown: disable voltage not acknowledged",
        "shutdown: heartbeat consumer off (0x1016:1 = 0) not acknowledged",
        "shutdown: NMT pre-operational not acknowledged"};
    fail(kWhat[shutdown_stage_], pending < 0 ? 0 : static_cast<std::size_t>(pending),
         rt::Reason::kTimeout);
    return;
  }
  if (shutdown_stage_ < 3)
    queue_all(shutdown_stage_ == 0 ? fi::controlword::kQuickStop : fi::controlword::kDisableVoltage,
              out);
}

bool CanMaster::step_consumer_off(std::uint64_t now_us, fi::Outbox& out) noexcept {
  bool all = true;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::SdoClient& c = sdo_[a];
    if (sdo_rx_valid_[a]) c.on_frame(sdo_rx_[a]);
    fi::CanFrame tx;
    bool send = false;
    c.on_tick(now_us, tx, send);
    if (send) out.push(tx);
    if (!interop_[a].consumer_heartbeat) continue;  // no 0x1016: nothing to switch off
    if (!consumer_off_sent_[a]) {
      consumer_off_sent_[a] = true;
      if (c.write(cfg_.axes[a].node, fi::od::kConsumerHeartbeat, 1, 0, 4, now_us, tx) ==
          fi::Result::kOk)
        out.push(tx);
    }
    switch (c.state()) {
      case fi::SdoClient::State::kDone:
        break;
      case fi::SdoClient::State::kBusy:
      case fi::SdoClient::State::kIdle:
        all = false;
        break;
      default: {
        char what[96];
        std::snprintf(what, sizeof what,
                      "shutdown: heartbeat consumer off (0x1016:1 = 0) failed (abort 0x%08X)",
                      static_cast<unsigned>(c.abort_code()));
        fail(what, a, rt::Reason::kProtocol);
        return false;
      }
    }
  }
  return all;
}

}  // namespace tissueq::hal_can
