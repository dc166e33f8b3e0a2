// Drive: dictionary, NMT slave, SDO server, heartbeat, faults.
// PDOs and the CSP motor model are in drive_pdo.cpp.
#include <cstdint>

#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

Drive::Drive(const DriveConfig& cfg) noexcept
    : cfg_(cfg), traits_(traits_of(cfg.personality)), pos_(cfg.initial_position) {}

void Drive::power_on(std::uint64_t now_us, Outbox& out) noexcept {
  now_us_ = now_us;
  // The axis keeps its physical position across a reset; everything else restarts.
  vel_ = 0.0;
  state_ = DriveState::kNotReadyToSwitchOn;
  last_cw_ = 0;
  following_error_ = limit_active_ = false;
  consumer_seen_ = consumer_lost_ = false;
  error_reset_pending_ = reset_armed_ = seg_active_ = false;
  last_sync_us_ = 0;
  sync_dt_us_ = 0;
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
  // boots-in-fault: a power stage not ready at power-on (statusword 0x0218);
  // unlike the injection above, one proper fault reset clears it.
  if (traits_.boots_in_fault && faults_.fault_at_start == 0) raise_fault(kBootFaultEmcy, out);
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
  if (on_segmented(f, out)) return;
  if (r == Result::kOk && req.command == SdoCommand::kAbort) return;  // client gave up
  if (r != Result::kOk) {
    resp.value = abort_code::kCommandSpecifier;
  } else if (faults_.abort_sdo && (faults_.abort_index == 0 || faults_.abort_index == req.index)) {
    resp.value = faults_.abort_code;
  } else if (OdEntry* e = od_.find(req.index, req.sub); e == nullptr) {
    resp.value = od_.has_index(req.index) ? abort_code::kNoSubIndex : abort_code::kNoObject;
  } else if (req.command == SdoCommand::kUploadRequest) {
    seg_active_ = false;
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
