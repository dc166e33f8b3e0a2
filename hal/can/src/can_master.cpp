// CanMaster: configuration, frame intake and the start-up phases (boot-up,
// identity, SDO configuration, NMT start, CiA 402 enable).
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
// Linux <linux/can/error.h> error classes (in the id of an error frame) and
// controller status bits (data[1]); copied so the pure part needs no kernel header.
constexpr std::uint32_t kErrCrtl = 0x004;
constexpr std::uint32_t kErrAck = 0x020;
constexpr std::uint32_t kErrBusOff = 0x040;
constexpr std::uint8_t kCrtlPassive = 0x10 | 0x20;  // RX / TX error passive

// 0x60C2: period = value x 10^exponent s with an 8-bit value; false if the
// period has no such exact form.
bool encode_period(std::uint32_t period_us, std::uint8_t& value, std::int8_t& exponent) noexcept {
  std::uint32_t v = period_us;
  std::int8_t e = -6;
  while (v > 255u && v % 10u == 0u) {
    v /= 10u;
    ++e;
  }
  if (v == 0u || v > 255u) return false;
  value = static_cast<std::uint8_t>(v);
  exponent = e;
  return true;
}

}  // namespace

const char* to_string(CanMaster::Phase p) noexcept {
  switch (p) {
    case CanMaster::Phase::kIdle:
      return "idle";
    case CanMaster::Phase::kWaitBoot:
      return "wait_boot";
    case CanMaster::Phase::kIdentity:
      return "identity";
    case CanMaster::Phase::kConfigure:
      return "configure";
    case CanMaster::Phase::kMapping:
      return "mapping";
    case CanMaster::Phase::kEnable:
      return "enable";
    case CanMaster::Phase::kJawClose:
      return "jaw_close";
    case CanMaster::Phase::kRunning:
      return "running";
    case CanMaster::Phase::kFailSafe:
      return "fail_safe";
    case CanMaster::Phase::kShutdown:
      return "shutdown";
    case CanMaster::Phase::kOff:
      return "off";
    case CanMaster::Phase::kFailed:
      return "failed";
  }
  return "unknown";
}

rt::Status CanMaster::configure(const CanArmConfig& cfg) noexcept {
  *this = CanMaster{};
  const rt::Status v = validate(cfg);
  std::uint8_t pv = 0;
  std::int8_t pe = 0;
  if (!v) return v;
  if (!encode_period(cfg.period_us, pv, pe)) return rt::Status::error(rt::Reason::kInvalidArgument);
  cfg_ = cfg;
  if (!kin_.configure(cfg.kinematics)) return rt::Status::error(rt::Reason::kInvalidArgument);
  period_value_ = pv;
  period_exponent_ = pe;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    const AxisConfig& ax = cfg_.axes[a];
    sup_[a].configure(ax.node, cfg_.heartbeat_timeout_us, cfg_.max_missed_tpdo);
    sdo_[a] = fi::SdoClient(cfg_.sdo_timeout_us);
    seq_[a] = fi::SdoSequencer(cfg_.sdo_timeout_us);
    pdo_reader_[a] = fi::PdoReader(cfg_.sdo_timeout_us);
    rx_layout_[a] = fi::default_rpdo1(ax.node);  // until the start-up reads the mapping back
  }
  configure_jaws();
  configured_ = true;
  return rt::Status::ok();
}

int CanMaster::axis_of(std::uint8_t node) const noexcept {
  for (std::size_t a = 0; a < n_axes(); ++a)
    if (cfg_.axes[a].node == node) return static_cast<int>(a);
  return -1;
}

void CanMaster::on_frame(const fi::CanFrame& f, std::uint64_t now_us) noexcept {
  if ((f.flags & fi::frame_flag::kError) != 0) {
    ++counters_.error_frames;
    const bool passive = (f.id & kErrCrtl) != 0 && (f.data[1] & kCrtlPassive) != 0;
    if ((f.id & (kErrBusOff | kErrAck)) != 0 || passive) bus_fault_ = true;
    return;
  }
  if ((f.flags & (fi::frame_flag::kRemote | fi::frame_flag::kExtended)) != 0) {
    ++counters_.unknown_frames;
    return;
  }
  const fi::FrameClass c = fi::classify(f);
  const int a = axis_of(c.node);
  const bool feedback = c.kind == fi::FrameKind::kTpdo && a >= 0 &&
                        f.id == sup_[static_cast<std::size_t>(a)].feedback_layout().cob_id;
  const bool from_drive = c.kind == fi::FrameKind::kHeartbeat || c.kind == fi::FrameKind::kEmcy ||
                          feedback || c.kind == fi::FrameKind::kSdoResponse;
  if (!from_drive || a < 0) {
    ++counters_.unknown_frames;
    return;
  }
  const auto ax = static_cast<std::size_t>(a);
  switch (c.kind) {
    case fi::FrameKind::kHeartbeat:
      if (f.len != 1) ++counters_.malformed;
      break;
    case fi::FrameKind::kEmcy: {
      fi::Emcy e;
      if (fi::decode_emcy(f, e) != fi::Result::kOk) {
        ++counters_.malformed;
      } else if (e.code != fi::emcy_code::kNoError) {
        last_emcy_[ax] = e.code;
      }
      break;
    }
    case fi::FrameKind::kTpdo:
      if (f.len != sup_[ax].feedback_layout().len) ++counters_.malformed;
      break;
    default:  // SDO response: kept for this step's transfer of that node
      if (f.len != 8) {
        ++counters_.malformed;
        return;
      }
      sdo_rx_[ax] = f;
      sdo_rx_valid_[ax] = true;
      return;
  }
  sup_[ax].on_frame(f, now_us);
}

void CanMaster::begin_startup(std::uint64_t now_us) noexcept {
  if (!configured_) {
    fail("start-up: not configured", 0, rt::Reason::kNotConfigured);
    return;
  }
  const CanArmConfig c = cfg_;
  (void)configure(c);  // fresh supervisors, sequencers, counters
  // What an EDS rules out is refused before any frame is sent.
  for (std::size_t a = 0; a < n_axes(); ++a)
    if (!check_eds(a)) return;
  phase_ = Phase::kWaitBoot;
  phase_start_us_ = now_us;
  deadline_us_ = now_us + cfg_.boot_timeout_us;
}

void CanMaster::fail(const char* what, std::size_t axis, rt::Reason why) noexcept {
  failure_reason_ = why;
  const std::uint16_t sw = sup_[axis].has_feedback() ? sup_[axis].feedback().statusword : 0;
  std::snprintf(failure_, sizeof failure_,
                "%s: drive %u state %s statusword 0x%04X last EMCY 0x%04X", what,
                static_cast<unsigned>(cfg_.axes[axis].node),
                sup_[axis].has_feedback() ? fi::to_string(fi::decode_state(sw)) : "no_feedback",
                static_cast<unsigned>(sw), static_cast<unsigned>(last_emcy_[axis]));
  phase_ = Phase::kFailed;
}

void CanMaster::produce_heartbeat(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (cfg_.master_heartbeat_ms == 0 || phase_ == Phase::kIdle || phase_ == Phase::kOff ||
      phase_ == Phase::kFailed)
    return;
  if (next_master_hb_us_ != 0 && now_us < next_master_hb_us_) return;
  fi::CanFrame f;
  if (fi::encode_heartbeat({cfg_.master_node, fi::NmtState::kOperational}, f) != fi::Result::kOk)
    return;
  out.push(f);
  ++counters_.master_heartbeats;
  // On schedule (no drift at the cycle's granularity); after a stall, from now.
  const std::uint64_t period = 1000ull * cfg_.master_heartbeat_ms;
  next_master_hb_us_ = next_master_hb_us_ == 0 ? now_us + period : next_master_hb_us_ + period;
  if (next_master_hb_us_ <= now_us) next_master_hb_us_ = now_us + period;
}

CanMaster::Phase CanMaster::step(std::uint64_t now_us, fi::Outbox& out) noexcept {
  produce_heartbeat(now_us, out);
  switch (phase_) {
    case Phase::kWaitBoot:
      step_boot(now_us, out);
      break;
    case Phase::kIdentity:
      step_identity(now_us, out);
      break;
    case Phase::kConfigure:
      step_configure(now_us, out);
      break;
    case Phase::kMapping:
      step_mapping(now_us, out);
      break;
    case Phase::kEnable:
      step_enable(now_us, out);
      break;
    case Phase::kJawClose:
      step_jaw_close(now_us, out);
      break;
    case Phase::kFailSafe:
      queue_all(fi::controlword::kQuickStop, out);
      break;
    case Phase::kShutdown:
      step_shutdown(now_us, out);
      break;
    default:
      break;
  }
  sdo_rx_valid_.fill(false);
  return phase_;
}

void CanMaster::step_boot(std::uint64_t now_us, fi::Outbox& out) noexcept {
  int missing = -1;
  for (std::size_t a = 0; a < n_axes(); ++a)
    if (!sup_[a].heartbeat().seen() && missing < 0) missing = static_cast<int>(a);
  if (missing < 0) {
    // Configuration only in pre-operational (CiA 301 PDO rules; a drive still
    // operational from an earlier run refuses re-mapping), then the probe.
    for (std::size_t a = 0; a < n_axes(); ++a) {
      fi::CanFrame f;
      if (fi::encode_nmt({fi::NmtCommand::kEnterPreOperational, cfg_.axes[a].node}, f) ==
          fi::Result::kOk)
        out.push(f);
      build_probe(a);
    }
    start_all(plan_, plan_len_);
    phase_ = Phase::kIdentity;
    return;
  }
  if (now_us > deadline_us_) {
    fail("start-up: no boot-up or heartbeat", static_cast<std::size_t>(missing),
         rt::Reason::kTimeout);
    return;
  }
  // A drive that booted before us and produces no heartbeat (0x1017 = 0, the CiA
  // 301 default) is silent: half way, ask the silent ones to reset their
  // communication, which makes them send boot-up.
  if (!reset_sent_ && now_us >= phase_start_us_ + cfg_.boot_timeout_us / 2) {
    reset_sent_ = true;
    for (std::size_t a = 0; a < n_axes(); ++a) {
      if (sup_[a].heartbeat().seen()) continue;
      fi::CanFrame f;
      if (fi::encode_nmt({fi::NmtCommand::kResetCommunication, cfg_.axes[a].node}, f) ==
          fi::Result::kOk)
        out.push(f);
    }
  }
}

void CanMaster::step_enable(std::uint64_t now_us, fi::Outbox& out) noexcept {
  bool all = true;
  int first_off = -1;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    const fi::AxisSupervisor& s = sup_[a];
    if (!s.has_feedback()) {
      all = false;
      if (first_off < 0) first_off = static_cast<int>(a);
      continue;
    }
    const std::uint16_t sw = s.feedback().statusword;
    const fi::DriveState st = fi::decode_state(sw);
    hold_[a] = s.feedback().position_actual;  // target = actual: enabling never jumps
    std::uint16_t cw = 0;
    if (st == fi::DriveState::kFault || st == fi::DriveState::kFaultReactionActive) {
      // One fault reset: the 0 -> 1 edge of bit 7 once, then bit 7 held (no new edge).
      if (!reset_used_[a]) {
        reset_used_[a] = true;
        reset_cycles_[a] = 0;
      } else if (++reset_cycles_[a] > cfg_.fault_reset_cycles) {
        fail("start-up: drive stays in fault after one fault reset", a, rt::Reason::kDeviceFault);
        return;
      }
      // Bit 7 stays high while the one reset acts; a later fault gets 0 (no edge).
      const bool first = reset_cycles_[a] == 0 || (last_cw_[a] & fi::controlword::kFaultReset) != 0;
      cw = st == fi::DriveState::kFault && first ? fi::controlword::kFaultReset : 0;
    } else {
      cw = en_[a].next(sw, true);
    }
    last_cw_[a] = cw;
    if (!en_[a].reached(sw, true)) {
      all = false;
      if (first_off < 0) first_off = static_cast<int>(a);
    }
    fi::CanFrame f;
    if (fi::encode_csp_rpdo(rx_layout_[a], cw, hold_[a], f) == fi::Result::kOk) out.push(f);
  }
  if (all) {
    for (auto& s : sup_) s.clear();  // a start-up EMCY that a reset cleared is history
    fault_ = FaultRecord{};
    bus_fault_ = false;
    // kRunning (the first write_cycle sends the setpoints and SYNC), or the
    // jaws close first (kJawClose).
    begin_jaw_close(now_us);
    return;
  }
  if (now_us > deadline_us_) {
    fail("start-up: CiA 402 enable timed out", static_cast<std::size_t>(first_off),
         rt::Reason::kTimeout);
    return;
  }
  sync(out);
}

void CanMaster::describe_fault(char* buf, std::size_t n) const noexcept {
  if (buf == nullptr || n == 0) return;
  std::snprintf(buf, n, "fault %s node %u state %s statusword 0x%04X emcy 0x%04X at %llu us",
                rt::to_string(fault_.reason), static_cast<unsigned>(fault_.node),
                fi::to_string(fault_.state), static_cast<unsigned>(fault_.statusword),
                static_cast<unsigned>(fault_.emcy_code),
                static_cast<unsigned long long>(fault_.time_us));
}

}  // namespace tissueq::hal_can
