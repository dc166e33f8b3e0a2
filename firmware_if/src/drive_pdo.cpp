// Drive: SDO write rules (CiA 301 PDO re-mapping), PDOs, CiA 402 and CSP motion.
#include <cmath>
#include <cstdint>

#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

namespace {
constexpr std::int32_t s32(std::uint32_t v) noexcept {
  return static_cast<std::int32_t>(v);
}
constexpr std::int8_t s8(std::uint32_t v) noexcept {
  return static_cast<std::int8_t>(static_cast<std::uint8_t>(v));
}
bool is_comm(std::uint16_t i) noexcept {
  return (i >= od::kRpdoComm && i < od::kRpdoComm + 4) ||
         (i >= od::kTpdoComm && i < od::kTpdoComm + 4);
}
bool is_mapping(std::uint16_t i) noexcept {
  return (i >= od::kRpdoMapping && i < od::kRpdoMapping + 4) ||
         (i >= od::kTpdoMapping && i < od::kTpdoMapping + 4);
}
bool pdo_valid(const ObjectDictionary& d, std::uint16_t comm) noexcept {
  return (d.get(comm, 1) & od::kPdoInvalid) == 0;
}
}  // namespace

std::uint32_t Drive::check_mapping_entry(bool rpdo, std::uint32_t entry) const noexcept {
  const auto index = static_cast<std::uint16_t>(entry >> 16);
  const auto sub = static_cast<std::uint8_t>(entry >> 8);
  const auto bits = static_cast<std::uint8_t>(entry);
  const OdEntry* e = od_.find(index, sub);
  if (e == nullptr || e->mappable != (rpdo ? Mappable::kRpdo : Mappable::kTpdo) ||
      e->bits != bits) {
    return abort_code::kNotMappable;
  }
  return 0;
}

std::uint32_t Drive::write_pdo_object(OdEntry& e, std::uint32_t value) noexcept {
  // strict-remap: no PDO communication / mapping change while operational.
  if (traits_.strict_remap && nmt_ == NmtState::kOperational && (e.sub == 1 || is_mapping(e.index)))
    return abort_code::kDeviceState;
  // strict-remap answers a wrong order with "unsupported access" (Copley,
  // CANopenNode); the full drive with "device state" (docs/protocol.md).
  const std::uint32_t order =
      traits_.strict_remap ? abort_code::kUnsupportedAccess : abort_code::kDeviceState;
  if (is_comm(e.index)) {
    const bool rpdo = e.index < od::kTpdoComm;
    if (e.sub == 1) {
      // CiA 301: bit 29 (29-bit id) unsupported here; the id of a valid PDO may
      // not change (disable it first with bit 31).
      if ((value & od::kPdoExtended) != 0 || (value & 0x1FFFF800u & ~od::kPdoExtended) != 0) {
        return abort_code::kValueRange;
      }
      const bool was_valid = (e.value & od::kPdoInvalid) == 0;
      const bool now_valid = (value & od::kPdoInvalid) == 0;
      if (was_valid && now_valid && (value & 0x7FF) != (e.value & 0x7FF)) {
        return abort_code::kValueRange;
      }
      if (now_valid && (value & 0x7FF) == 0) {
        return abort_code::kValueRange;
      }
    } else if (e.sub == 2) {
      // Implemented: synchronous (1..240, every n-th SYNC) for both; RPDOs may
      // also be event-driven (254/255: applied on reception).
      const bool ok = (value >= 1 && value <= 240) || (rpdo && (value == 254 || value == 255));
      if (!ok) return abort_code::kValueRange;
    }
  } else {
    const bool rpdo = e.index < od::kTpdoMapping;
    const auto comm = static_cast<std::uint16_t>(e.index - 0x200);
    // CiA 301 re-mapping: the PDO must be disabled (COB-ID bit 31) and, for the
    // entries, sub 0 must be 0 first.
    if (pdo_valid(od_, comm)) return order;
    if (e.sub == 0) {
      if (value > 8) return abort_code::kValueRange;
      std::uint32_t total = 0;
      for (std::uint8_t s = 1; s <= value; ++s) {
        const std::uint32_t entry = od_.get(e.index, s);
        if (check_mapping_entry(rpdo, entry) != 0) return abort_code::kNotMappable;
        total += entry & 0xFF;
      }
      if (total > 64) return abort_code::kPdoTooLong;
    } else {
      if (od_.get(e.index, 0) != 0) return order;
      if (value != 0 && check_mapping_entry(rpdo, value) != 0) return abort_code::kNotMappable;
    }
  }
  return 0;
}

std::uint32_t Drive::write_object(OdEntry& e, std::uint32_t value) noexcept {
  if (is_comm(e.index) || is_mapping(e.index)) {
    if (const std::uint32_t code = write_pdo_object(e, value); code != 0) return code;
  } else if (e.index == od::kModesOfOperation) {
    // CSP only; no-csp accepts the modes its 0x6502 names (pp, pv, hm, ip) but
    // refuses CSP. Its motor model only moves in CSP, so those modes hold still.
    const std::int8_t m = s8(value);
    const bool ok = traits_.csp ? m == od::kModeCsp : (m == 1 || m == 3 || m == 6 || m == 7);
    if (!ok) return abort_code::kValueRange;
    od_.set(od::kModesDisplay, 0, value);
  } else if (e.index == od::kInterpolationPeriod && e.sub == 2) {
    if (s8(value) < -6 || s8(value) > -1) return abort_code::kValueRange;
  } else if (e.index == od::kInterpolationPeriod && e.sub == 1) {
    if (value == 0) return abort_code::kValueTooLow;
    if (traits_.ms_period && value > 100) return abort_code::kValueTooHigh;  // 1..100 ms
  } else if (e.index == od::kMaxMotorSpeed || e.index == od::kMaxAcceleration) {
    if (value == 0) return abort_code::kValueTooLow;
  }
  e.value = value;
  if (e.index == od::kProducerHeartbeat) next_heartbeat_us_ = now_us_ + 1000ull * value;
  if (e.index == od::kControlword) apply_controlword(static_cast<std::uint16_t>(value));
  return 0;
}

void Drive::apply_controlword(std::uint16_t cw) noexcept {
  DriveCommand c = decode_command(cw, last_cw_);
  last_cw_ = cw;
  if (traits_.boots_in_fault && state_ == DriveState::kFault) {
    // Technosoft-like: the reset acts only once bit 7 has been high for 1 ms
    // after its rising edge (a shorter pulse is missed).
    if (c == DriveCommand::kFaultReset) {
      reset_armed_ = true;
      reset_edge_us_ = now_us_;
      c = DriveCommand::kNone;
    } else if ((cw & controlword::kFaultReset) == 0) {
      reset_armed_ = false;
    } else if (reset_armed_ && now_us_ >= reset_edge_us_ + 1000) {
      reset_armed_ = false;
      c = DriveCommand::kFaultReset;
    }
    if (c != DriveCommand::kFaultReset) {
      publish();
      return;
    }
  }
  const DriveState before = state_;
  if (c == DriveCommand::kFaultReset && state_ == DriveState::kFault &&
      faults_.fault_at_start != 0) {
    publish();  // injected: a fault that no reset clears
    return;
  }
  if (c == DriveCommand::kFaultReset && state_ == DriveState::kFault) {
    od_.set(od::kErrorRegister, 0, 0);
    following_error_ = false;
    error_reset_pending_ = true;  // CiA 301 §7.2.7: EMCY 0x0000 when errors clear
  }
  state_ = next_state(state_, c, std::fabs(vel_) < 1e-9);
  if (state_ == DriveState::kOperationEnabled && before != DriveState::kOperationEnabled) {
    syncs_enabled_ = 0;
  }
  publish();
}

void Drive::on_rpdo(int n, const CanFrame& f, Outbox& out) noexcept {
  const auto map = static_cast<std::uint16_t>(od::kRpdoMapping + n - 1);
  const std::uint32_t count = od_.get(map, 0);
  std::uint32_t bits = 0;
  for (std::uint8_t s = 1; s <= count && s <= 8; ++s) bits += od_.get(map, s) & 0xFF;
  if (f.len > 8 || f.len * 8u < bits) {  // CiA 301: too short -> EMCY 0x8210, ignore
    send_emcy(emcy_code::kPdoLength, out);
    return;
  }
  PendingRpdo& p = rpdo_pending_[static_cast<std::size_t>(n - 1)];
  p.valid = true;
  p.len = f.len;
  for (int i = 0; i < 8; ++i) p.data[i] = f.data[i];
  const std::uint32_t type = od_.get(static_cast<std::uint16_t>(od::kRpdoComm + n - 1), 2);
  if (type >= 254) apply_rpdo(n);  // event-driven: act now; synchronous: at next SYNC
}

void Drive::apply_rpdo(int n) noexcept {
  PendingRpdo& p = rpdo_pending_[static_cast<std::size_t>(n - 1)];
  if (!p.valid) return;
  p.valid = false;
  const auto map = static_cast<std::uint16_t>(od::kRpdoMapping + n - 1);
  const std::uint32_t count = od_.get(map, 0);
  std::uint32_t byte = 0;
  for (std::uint8_t s = 1; s <= count && s <= 8; ++s) {
    const std::uint32_t entry = od_.get(map, s);
    const std::uint32_t len = (entry & 0xFF) / 8;
    if (byte + len > 8) return;
    std::uint32_t v = 0;
    for (std::uint32_t b = 0; b < len; ++b)
      v |= static_cast<std::uint32_t>(p.data[byte + b]) << (8 * b);
    byte += len;
    const auto index = static_cast<std::uint16_t>(entry >> 16);
    od_.set(index, static_cast<std::uint8_t>(entry >> 8), v);
    if (index == od::kControlword) apply_controlword(static_cast<std::uint16_t>(v));
    if (index == od::kModesOfOperation && s8(v) == od::kModeCsp) od_.set(od::kModesDisplay, 0, v);
  }
}

void Drive::send_tpdo(int n, std::uint64_t now_us, Outbox& out) noexcept {
  const auto comm = static_cast<std::uint16_t>(od::kTpdoComm + n - 1);
  const auto map = static_cast<std::uint16_t>(od::kTpdoMapping + n - 1);
  CanFrame f;
  f.id = od_.get(comm, 1) & 0x7FF;
  const std::uint32_t count = od_.get(map, 0);
  std::uint32_t byte = 0;
  for (std::uint8_t s = 1; s <= count && s <= 8; ++s) {
    const std::uint32_t entry = od_.get(map, s);
    const std::uint32_t len = (entry & 0xFF) / 8;
    if (byte + len > 8) break;
    const std::uint32_t v =
        od_.get(static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8));
    for (std::uint32_t b = 0; b < len; ++b)
      f.data[byte + b] = static_cast<std::uint8_t>(v >> (8 * b));
    byte += len;
  }
  f.len = static_cast<std::uint8_t>(byte);
  if (faults_.malformed && n == 1 && f.len > 3) f.len = 3;
  ++tpdo_count_;
  if (faults_.drop_tpdo_every != 0 && syncs_in_op_ >= faults_.drop_tpdo_after_syncs &&
      tpdo_count_ % faults_.drop_tpdo_every == 0)
    return;
  if (faults_.delay_tpdo_us != 0) {
    if (delayed_count_ < delayed_.size())
      delayed_[delayed_count_++] = {now_us + faults_.delay_tpdo_us, f};
    return;
  }
  out.push(f);
  ++tpdos_sent_;
}

void Drive::check_sync_period(Outbox& out) noexcept {
  // ms-period: a sync timeout when the interpolation period 0x60C2 (ms here)
  // is not the SYNC period 0x1006 (us) the master announced.
  if (!traits_.ms_period || state_ != DriveState::kOperationEnabled) return;
  if (od_.get(od::kSyncPeriod, 0) != 1000u * od_.get(od::kInterpolationPeriod, 1))
    raise_fault(emcy_code::kCommunication, out);
}

void Drive::on_sync(std::uint64_t now_us, Outbox& out) noexcept {
  if (last_sync_us_ != 0 && now_us > last_sync_us_)
    sync_dt_us_ = static_cast<std::uint32_t>(now_us - last_sync_us_);
  last_sync_us_ = now_us;
  const bool was_enabled = state_ == DriveState::kOperationEnabled;
  for (int n = 1; n <= 4; ++n) {
    const auto comm = static_cast<std::uint16_t>(od::kRpdoComm + n - 1);
    if (pdo_valid(od_, comm) && od_.get(comm, 2) <= 240) apply_rpdo(n);
  }
  check_sync_period(out);
  step_motor(out);
  if (was_enabled && state_ == DriveState::kOperationEnabled) ++syncs_in_op_;
  // Injected EMCY: N SYNCs in operation enabled pass normally, the next faults.
  if (was_enabled && state_ == DriveState::kOperationEnabled && faults_.emcy_code != 0 &&
      ++syncs_enabled_ > faults_.emcy_after_syncs) {
    raise_fault(faults_.emcy_code, out);
    faults_.emcy_code = 0;  // one shot
  }
  for (int n = 1; n <= 4; ++n) {
    const auto comm = static_cast<std::uint16_t>(od::kTpdoComm + n - 1);
    if (!pdo_valid(od_, comm)) continue;
    const std::uint32_t type = od_.get(comm, 2);
    auto& k = tpdo_sync_count_[static_cast<std::size_t>(n - 1)];
    if (type >= 1 && type <= 240 && ++k >= type) {
      k = 0;
      send_tpdo(n, now_us, out);
    }
  }
}

double Drive::period_s() const noexcept {
  if (traits_.interpolation_period) {
    const double v = od_.get(od::kInterpolationPeriod, 1);
    return v * std::pow(10.0, s8(od_.get(od::kInterpolationPeriod, 2)));
  }
  // No 0x60C2: interpolate over the SYNC period (the measured SYNC interval;
  // 1 ms until two SYNCs were seen).
  return sync_dt_us_ != 0 ? sync_dt_us_ * 1e-6 : 1e-3;
}

void Drive::step_motor(Outbox& out) noexcept {
  const double dt = period_s();
  const double vmax = traits_.limits ? od_.get(od::kMaxMotorSpeed, 0) : cfg_.max_speed;
  const double amax = traits_.limits ? od_.get(od::kMaxAcceleration, 0) : cfg_.max_acceleration;
  const bool csp = s8(od_.get(od::kModesDisplay, 0)) == od::kModeCsp;
  double target = pos_;
  limit_active_ = false;
  if (state_ == DriveState::kOperationEnabled && csp) {
    target = s32(od_.get(od::kTargetPosition, 0));
    const double lo = s32(od_.get(od::kSoftwareLimits, 1));
    const double hi = s32(od_.get(od::kSoftwareLimits, 2));
    if (lo < hi && (target < lo || target > hi)) {  // min = max: limits off (CiA 402)
      target = target < lo ? lo : hi;
      limit_active_ = true;
    }
  }
  double v_des = 0.0;
  if (state_ == DriveState::kOperationEnabled && csp) {
    // Position loop reaching the target in one period where the limits allow,
    // braking early enough not to overshoot: the fastest speed from which
    // steps shrinking by a*dt each stop within |e| (discrete v^2 = 2 a d).
    const double e = target - pos_;
    const double adt = amax * dt;
    const double brake = adt * (std::sqrt(0.25 + 2.0 * std::fabs(e) / (adt * dt)) - 0.5);
    const double mag = std::fmin(std::fmin(std::fabs(e) / dt, brake), vmax);
    v_des = e >= 0 ? mag : -mag;
  }
  // Quick stop and disabled states ramp to zero at the acceleration limit.
  const double dv = std::fmax(-amax * dt, std::fmin(amax * dt, v_des - vel_));
  vel_ += dv;
  pos_ += vel_ * dt;
  if (state_ == DriveState::kQuickStopActive || state_ == DriveState::kOperationEnabled) {
    // stays powered; in QuickStopActive the ramp ends in T12
  } else {
    vel_ = 0.0;  // brake engaged
  }
  if (state_ == DriveState::kQuickStopActive && std::fabs(vel_) < 1e-9) {
    state_ = next_state(state_, DriveCommand::kNone, true);
  }
  if (state_ == DriveState::kOperationEnabled && csp) {
    const std::uint32_t window =
        traits_.limits ? od_.get(od::kFollowingErrorWindow, 0) : cfg_.following_error_window;
    const double fe = std::fabs(target - pos_);
    if (window != 0xFFFFFFFFu && fe > window) {
      following_error_ = true;
      raise_fault(emcy_code::kFollowingError, out);
    }
  }
  publish();
}

std::uint16_t Drive::statusword() const noexcept {
  std::uint16_t sw = encode_state(state_) | statusword::kRemote;
  if (traits_.boots_in_fault && state_ == DriveState::kFault) sw |= statusword::kVoltageEnabled;
  if (state_ == DriveState::kReadyToSwitchOn || state_ == DriveState::kSwitchedOn ||
      state_ == DriveState::kOperationEnabled || state_ == DriveState::kQuickStopActive) {
    sw |= statusword::kVoltageEnabled;
  }
  const bool csp = s8(od_.get(od::kModesDisplay, 0)) == od::kModeCsp;
  if (state_ == DriveState::kOperationEnabled && csp) sw |= statusword::kFollowsTarget;
  if (following_error_) sw |= statusword::kFollowingError;
  if (limit_active_) sw |= statusword::kInternalLimit;
  return sw;
}

std::int32_t Drive::position() const noexcept {
  return static_cast<std::int32_t>(std::lround(pos_));
}

void Drive::publish() noexcept {
  od_.set(od::kStatusword, 0, statusword());
  od_.set(od::kPositionActual, 0, static_cast<std::uint32_t>(position()));
  od_.set(od::kVelocityActual, 0,
          static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(vel_))));
  if (state_ != DriveState::kOperationEnabled) {
    // Outside operation the drive's target tracks the axis, so enabling never jumps.
    od_.set(od::kTargetPosition, 0, static_cast<std::uint32_t>(position()));
  }
}

}  // namespace tissueq::firmware_if
