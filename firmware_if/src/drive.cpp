// Drive: dictionary, NMT slave, SDO server, heartbeat, faults.
// PDOs and the CSP motor model are in drive_pdo.cpp.
#include <cstdint>

#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

namespace {
constexpr std::uint32_t u32(std::int32_t v) noexcept {
  return static_cast<std::uint32_t>(v);
}
}  // namespace

Drive::Drive(const DriveConfig& cfg) noexcept : cfg_(cfg), pos_(cfg.initial_position) {}

void Drive::build_dictionary() noexcept {
  const std::uint8_t n = cfg_.node;
  od_.clear();
  // Device type: profile 402 in the low 16 bits, 0x0002 = servo drive.
  od_.add(od::kDeviceType, 0, 32, Access::kReadOnly, 0x00020000u | od::kDeviceProfile402);
  od_.add(od::kErrorRegister, 0, 8, Access::kReadOnly, 0);
  od_.add(od::kConsumerHeartbeat, 0, 8, Access::kReadOnly, 1);
  od_.add(od::kConsumerHeartbeat, 1, 32, Access::kReadWrite, 0);  // (node << 16) | ms
  od_.add(od::kProducerHeartbeat, 0, 16, Access::kReadWrite, cfg_.heartbeat_ms);
  od_.add(od::kIdentity, 0, 8, Access::kReadOnly, 4);
  od_.add(od::kIdentity, 1, 32, Access::kReadOnly, cfg_.vendor_id);
  od_.add(od::kIdentity, 2, 32, Access::kReadOnly, cfg_.product_code);
  od_.add(od::kIdentity, 3, 32, Access::kReadOnly, cfg_.revision);
  od_.add(od::kIdentity, 4, 32, Access::kReadOnly, n);  // serial number
  for (std::uint16_t p = 0; p < 4; ++p) {
    // CiA 301 defaults: PDO1 valid, PDO2..4 disabled; default COB-IDs; type 255.
    const std::uint32_t invalid = p == 0 ? 0 : od::kPdoInvalid;
    od_.add(od::kRpdoComm + p, 0, 8, Access::kReadOnly, 2);
    od_.add(od::kRpdoComm + p, 1, 32, Access::kReadWrite, invalid | (cob::rpdo(p + 1) + n));
    od_.add(od::kRpdoComm + p, 2, 8, Access::kReadWrite, 255);
    od_.add(od::kTpdoComm + p, 0, 8, Access::kReadOnly, 2);
    od_.add(od::kTpdoComm + p, 1, 32, Access::kReadWrite, invalid | (cob::tpdo(p + 1) + n));
    od_.add(od::kTpdoComm + p, 2, 8, Access::kReadWrite, 1);
    od_.add(od::kRpdoMapping + p, 0, 8, Access::kReadWrite, 0);
    od_.add(od::kTpdoMapping + p, 0, 8, Access::kReadWrite, 0);
    for (std::uint8_t s = 1; s <= 8; ++s) {
      od_.add(od::kRpdoMapping + p, s, 32, Access::kReadWrite, 0);
      od_.add(od::kTpdoMapping + p, s, 32, Access::kReadWrite, 0);
    }
  }
  // Power-on mapping = the default CSP mapping (the master re-writes it anyway).
  od_.set(od::kRpdoMapping, 0, 2);
  od_.set(od::kRpdoMapping, 1, od::map_entry(od::kControlword, 0, 16));
  od_.set(od::kRpdoMapping, 2, od::map_entry(od::kTargetPosition, 0, 32));
  od_.set(od::kRpdoComm, 2, 1);
  od_.set(od::kTpdoMapping, 0, 2);
  od_.set(od::kTpdoMapping, 1, od::map_entry(od::kStatusword, 0, 16));
  od_.set(od::kTpdoMapping, 2, od::map_entry(od::kPositionActual, 0, 32));
  const auto pos = u32(static_cast<std::int32_t>(pos_));
  od_.add(od::kControlword, 0, 16, Access::kReadWrite, 0, Mappable::kRpdo);
  od_.add(od::kStatusword, 0, 16, Access::kReadOnly, 0, Mappable::kTpdo);
  od_.add(od::kModesOfOperation, 0, 8, Access::kReadWrite, 0, Mappable::kRpdo);
  od_.add(od::kModesDisplay, 0, 8, Access::kReadOnly, 0, Mappable::kTpdo);
  od_.add(od::kPositionActual, 0, 32, Access::kReadOnly, pos, Mappable::kTpdo);
  od_.add(od::kFollowingErrorWindow, 0, 32, Access::kReadWrite, cfg_.following_error_window);
  od_.add(od::kVelocityActual, 0, 32, Access::kReadOnly, 0, Mappable::kTpdo);
  od_.add(od::kTargetPosition, 0, 32, Access::kReadWrite, pos, Mappable::kRpdo);
  od_.add(od::kSoftwareLimits, 0, 8, Access::kReadOnly, 2);
  od_.add(od::kSoftwareLimits, 1, 32, Access::kReadWrite, 0);  // min = max = 0: no limits
  od_.add(od::kSoftwareLimits, 2, 32, Access::kReadWrite, 0);
  od_.add(od::kMaxMotorSpeed, 0, 32, Access::kReadWrite, cfg_.max_speed);
  od_.add(od::kInterpolationPeriod, 0, 8, Access::kReadOnly, 2);
  od_.add(od::kInterpolationPeriod, 1, 8, Access::kReadWrite, 1);  // 1 x 10^-3 s
  od_.add(od::kInterpolationPeriod, 2, 8, Access::kReadWrite, u32(-3));
  od_.add(od::kMaxAcceleration, 0, 32, Access::kReadWrite, cfg_.max_acceleration);
}

void Drive::power_on(std::uint64_t now_us, Outbox& out) noexcept {
  now_us_ = now_us;
  // The axis keeps its physical position across a reset; everything else restarts.
  vel_ = 0.0;
  state_ = DriveState::kNotReadyToSwitchOn;
  last_cw_ = 0;
  following_error_ = limit_active_ = false;
  consumer_seen_ = consumer_lost_ = false;
  error_reset_pending_ = false;
  syncs_enabled_ = tpdo_count_ = syncs_in_op_ = 0;
  tpdo_sync_count_ = {};
  rpdo_pending_ = {};
  delayed_count_ = 0;
  build_dictionary();
  send_heartbeat(out, static_cast<std::uint8_t>(NmtState::kBootUp));
  nmt_ = NmtState::kPreOperational;
  state_ = next_state(state_, DriveCommand::kNone, false);  // T1: self-test done
  publish();
  if (faults_.fault_at_start != 0) raise_fault(faults_.fault_at_start, out);  // injected
  const std::uint16_t hb = static_cast<std::uint16_t>(od_.get(od::kProducerHeartbeat, 0));
  next_heartbeat_us_ = now_us + 1000ull * hb;
}

void Drive::send_heartbeat(Outbox& out, std::uint8_t state) noexcept {
  CanFrame f;
  f.id = cob::kHeartbeat + cfg_.node;
  f.len = faults_.malformed && state != 0 ? 2 : 1;
  f.data[0] = state;
  out.push(f);
}

void Drive::send_emcy(std::uint16_t code, Outbox& out) noexcept {
  Emcy e;
  e.node = cfg_.node;
  e.code = code;
  e.error_register = static_cast<std::uint8_t>(od_.get(od::kErrorRegister, 0));
  CanFrame f;
  if (encode_emcy(e, f) == Result::kOk) out.push(f);
}

void Drive::raise_fault(std::uint16_t code, Outbox& out) noexcept {
  // Error register 0x1001: bit 0 generic, bit 4 communication (0x81xx), bit 5
  // device profile specific (0x86xx position errors).
  std::uint32_t reg = 0x01;
  if ((code & 0xFF00) == 0x8100) reg |= 0x10;
  if ((code & 0xFF00) == 0x8600) reg |= 0x20;
  od_.set(od::kErrorRegister, 0, reg);
  state_ = DriveState::kFaultReactionActive;                // T13
  vel_ = 0.0;                                               // the reaction: brake, power off
  state_ = next_state(state_, DriveCommand::kNone, false);  // T14
  publish();
  send_emcy(code, out);
}

void Drive::on_frame(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept {
  now_us_ = now_us;
  dispatch(f, now_us, out);
  if (error_reset_pending_) {
    error_reset_pending_ = false;
    send_emcy(emcy_code::kNoError, out);
  }
}

void Drive::dispatch(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept {
  const FrameClass c = classify(f);
  if (c.kind == FrameKind::kNmt) return on_nmt(f, now_us, out);
  if (c.kind == FrameKind::kHeartbeat) {
    const std::uint32_t cons = od_.get(od::kConsumerHeartbeat, 1);
    if (c.node == ((cons >> 16) & 0x7F) && (cons & 0xFFFF) != 0) {
      consumer_seen_ = true;
      consumer_lost_ = false;
      consumer_last_us_ = now_us;
    }
    return;
  }
  if (nmt_ == NmtState::kStopped) return;  // only NMT and heartbeat while stopped
  if (c.kind == FrameKind::kSdoRequest && c.node == cfg_.node) return on_sdo(f, out);
  if (nmt_ != NmtState::kOperational) return;  // PDOs and SYNC only when operational
  if (c.kind == FrameKind::kSync) {
    Sync s;
    if (decode_sync(f, s) == Result::kOk) on_sync(now_us, out);
    return;
  }
  if (c.kind == FrameKind::kRpdo) {
    for (int n = 1; n <= 4; ++n) {
      const std::uint32_t id = od_.get(static_cast<std::uint16_t>(od::kRpdoComm + n - 1), 1);
      if ((id & od::kPdoInvalid) == 0 && (id & 0x7FF) == f.id) return on_rpdo(n, f, out);
    }
  }
}

void Drive::on_nmt(const CanFrame& f, std::uint64_t now_us, Outbox& out) noexcept {
  Nmt m;
  if (decode_nmt(f, m) != Result::kOk || (m.node != 0 && m.node != cfg_.node)) return;
  switch (m.command) {
    case NmtCommand::kStart:
      nmt_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      power_on(now_us, out);
      break;
  }
}

void Drive::on_sdo(const CanFrame& f, Outbox& out) noexcept {
  std::uint8_t node = 0;
  Sdo req;
  const Result r = decode_sdo_request(f, node, req);
  Sdo resp;
  resp.index = req.index;
  resp.sub = req.sub;
  resp.command = SdoCommand::kAbort;
  if (r == Result::kBadLength || r == Result::kNotCanopen || r == Result::kWrongId) return;
  if (r == Result::kOk && req.command == SdoCommand::kAbort) return;  // client gave up
  if (r != Result::kOk) {
    resp.value = abort_code::kCommandSpecifier;
  } else if (faults_.abort_sdo && (faults_.abort_index == 0 || faults_.abort_index == req.index)) {
    resp.value = faults_.abort_code;
  } else if (OdEntry* e = od_.find(req.index, req.sub); e == nullptr) {
    resp.value = od_.has_index(req.index) ? abort_code::kNoSubIndex : abort_code::kNoObject;
  } else if (req.command == SdoCommand::kUploadRequest) {
    if (e->access == Access::kWriteOnly) {
      resp.value = abort_code::kWriteOnly;
    } else {
      resp.command = SdoCommand::kUploadResponse;
      resp.size = static_cast<std::uint8_t>(e->bits / 8);
      resp.value = e->value;
    }
  } else if (e->access == Access::kReadOnly) {
    resp.value = abort_code::kReadOnly;
  } else if (req.size * 8 != e->bits) {
    resp.value = abort_code::kLengthMismatch;
  } else if (const std::uint32_t code = write_object(*e, req.value); code != 0) {
    resp.value = code;
  } else {
    resp.command = SdoCommand::kDownloadResponse;
  }
  CanFrame tx;
  if (encode_sdo_response(cfg_.node, resp, tx) == Result::kOk) out.push(tx);
}

void Drive::on_tick(std::uint64_t now_us, Outbox& out) noexcept {
  now_us_ = now_us;
  const std::uint16_t hb = static_cast<std::uint16_t>(od_.get(od::kProducerHeartbeat, 0));
  if (hb != 0 && now_us >= next_heartbeat_us_) {
    if (!faults_.stop_heartbeat) send_heartbeat(out, static_cast<std::uint8_t>(nmt_));
    next_heartbeat_us_ = now_us + 1000ull * hb;
  }
  const std::uint32_t cons = od_.get(od::kConsumerHeartbeat, 1);
  const std::uint64_t cons_us = 1000ull * (cons & 0xFFFF);
  if (cons_us != 0 && consumer_seen_ && !consumer_lost_ && now_us > consumer_last_us_ + cons_us) {
    consumer_lost_ = true;  // CiA 301: heartbeat event -> EMCY 0x8130; drive faults
    raise_fault(emcy_code::kHeartbeatError, out);
  }
  std::size_t keep = 0;
  for (std::size_t i = 0; i < delayed_count_; ++i) {
    if (delayed_[i].due_us <= now_us) {
      out.push(delayed_[i].frame);
      ++tpdos_sent_;
    } else {
      delayed_[keep++] = delayed_[i];
    }
  }
  delayed_count_ = keep;
}

std::uint64_t Drive::next_deadline_us() const noexcept {
  std::uint64_t t = UINT64_MAX;
  if (od_.get(od::kProducerHeartbeat, 0) != 0) t = next_heartbeat_us_;
  const std::uint32_t cons = od_.get(od::kConsumerHeartbeat, 1);
  if ((cons & 0xFFFF) != 0 && consumer_seen_ && !consumer_lost_) {
    const std::uint64_t c = consumer_last_us_ + 1000ull * (cons & 0xFFFF) + 1;
    if (c < t) t = c;
  }
  for (std::size_t i = 0; i < delayed_count_; ++i) {
    if (delayed_[i].due_us < t) t = delayed_[i].due_us;
  }
  return t;
}

}  // namespace tissueq::firmware_if
