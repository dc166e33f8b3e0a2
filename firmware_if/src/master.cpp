#include "tissueq/firmware_if/master.hpp"

namespace tissueq::firmware_if {

// ---- SdoClient ----

Result SdoClient::begin(const Sdo& m, std::uint8_t node, std::uint64_t now_us,
                        CanFrame& out) noexcept {
  if (state_ == State::kBusy) return Result::kBadValue;
  CanFrame f;
  const Result r = encode_sdo_request(node, m, f);
  if (r != Result::kOk) return r;
  out = f;
  request_ = m;
  node_ = node;
  deadline_us_ = now_us + timeout_us_;
  value_ = abort_ = 0;
  size_ = 0;
  state_ = State::kBusy;
  return Result::kOk;
}

Result SdoClient::write(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                        std::uint32_t value, std::uint8_t size, std::uint64_t now_us,
                        CanFrame& out) noexcept {
  return begin({SdoCommand::kDownloadRequest, index, sub, size, value}, node, now_us, out);
}

Result SdoClient::read(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                       std::uint64_t now_us, CanFrame& out) noexcept {
  return begin({SdoCommand::kUploadRequest, index, sub, 0, 0}, node, now_us, out);
}

SdoClient::State SdoClient::on_frame(const CanFrame& f) noexcept {
  if (state_ != State::kBusy || f.id != cob::kSdoTx + node_) return state_;
  std::uint8_t node = 0;
  Sdo m;
  if (decode_sdo_response(f, node, m) != Result::kOk) {
    state_ = State::kProtocolError;
    return state_;
  }
  if (m.index != request_.index || m.sub != request_.sub) {
    state_ = State::kProtocolError;
  } else if (m.command == SdoCommand::kAbort) {
    abort_ = m.value;
    state_ = State::kAborted;
  } else if (request_.command == SdoCommand::kDownloadRequest &&
             m.command == SdoCommand::kDownloadResponse) {
    state_ = State::kDone;
  } else if (request_.command == SdoCommand::kUploadRequest &&
             m.command == SdoCommand::kUploadResponse) {
    value_ = m.value;
    size_ = m.size;
    state_ = State::kDone;
  } else {
    state_ = State::kProtocolError;
  }
  return state_;
}

SdoClient::State SdoClient::on_tick(std::uint64_t now_us, CanFrame& abort_out,
                                    bool& send_abort) noexcept {
  send_abort = false;
  if (state_ == State::kBusy && now_us >= deadline_us_) {
    state_ = State::kTimedOut;
    abort_ = abort_code::kTimeout;
    const Sdo a{SdoCommand::kAbort, request_.index, request_.sub, 0, abort_code::kTimeout};
    send_abort = encode_sdo_request(node_, a, abort_out) == Result::kOk;
  }
  return state_;
}

// ---- start-up plan ----

std::size_t build_csp_setup(std::uint8_t node, const CspSetup& c, SdoStep* out,
                            std::size_t cap) noexcept {
  if (!valid_node(node) || out == nullptr || cap < kCspSetupSteps) return 0;
  std::size_t n = 0;
  auto w = [&](std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v) {
    out[n++] = SdoStep{true, i, s, size, v, 0, 0};
  };
  auto r = [&](std::uint16_t i, std::uint8_t s, std::uint32_t mask, std::uint32_t want) {
    out[n++] = SdoStep{false, i, s, 0, 0, mask, want};
  };
  r(od::kDeviceType, 0, 0xFFFF, od::kDeviceProfile402);
  // CiA 301 re-mapping, RPDO1 then TPDO1.
  struct PdoPlan {
    std::uint16_t comm, map;
    std::uint32_t cob, e1, e2;
  };
  const PdoPlan pdos[2] = {
      {od::kRpdoComm, od::kRpdoMapping, cob::kRpdo1 + node, od::map_entry(od::kControlword, 0, 16),
       od::map_entry(od::kTargetPosition, 0, 32)},
      {od::kTpdoComm, od::kTpdoMapping, cob::kTpdo1 + node, od::map_entry(od::kStatusword, 0, 16),
       od::map_entry(od::kPositionActual, 0, 32)}};
  for (const PdoPlan& p : pdos) {
    w(p.comm, 1, 4, od::kPdoInvalid | p.cob);  // disable
    w(p.map, 0, 1, 0);                         // mapping off
    w(p.map, 1, 4, p.e1);
    w(p.map, 2, 4, p.e2);
    w(p.map, 0, 1, 2);       // mapping on, 2 entries
    w(p.comm, 2, 1, 1);      // transmission type 1: every SYNC
    w(p.comm, 1, 4, p.cob);  // enable
  }
  w(od::kProducerHeartbeat, 0, 2, c.heartbeat_ms);
  w(od::kConsumerHeartbeat, 1, 4,
    c.master_node != 0
        ? (static_cast<std::uint32_t>(c.master_node) << 16) | c.master_heartbeat_timeout_ms
        : 0u);
  w(od::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(od::kModeCsp));
  r(od::kModesDisplay, 0, 0xFF, static_cast<std::uint8_t>(od::kModeCsp));
  w(od::kInterpolationPeriod, 1, 1, c.period_value);
  w(od::kInterpolationPeriod, 2, 1, static_cast<std::uint8_t>(c.period_exponent));
  w(od::kFollowingErrorWindow, 0, 4, c.following_error_window);
  w(od::kSoftwareLimits, 1, 4, static_cast<std::uint32_t>(c.limit_min));
  w(od::kSoftwareLimits, 2, 4, static_cast<std::uint32_t>(c.limit_max));
  return n;
}

// ---- SdoSequencer ----

void SdoSequencer::start(std::uint8_t node, const SdoStep* steps, std::size_t n) noexcept {
  steps_ = steps;
  count_ = steps != nullptr && n <= kMaxSteps ? n : 0;
  outcome_.fill(StepOutcome::kPending);
  value_.fill(0);
  index_ = 0;
  node_ = node;
  client_.reset();
  state_ = State::kRunning;
}

SdoSequencer::State SdoSequencer::step(const CanFrame* rx, std::uint64_t now_us, CanFrame& tx,
                                       bool& send) noexcept {
  send = false;
  if (state_ != State::kRunning) return state_;
  if (rx != nullptr) client_.on_frame(*rx);
  client_.on_tick(now_us, tx, send);
  switch (client_.state()) {
    case SdoClient::State::kBusy:
      return state_;
    case SdoClient::State::kDone: {
      const SdoStep& s = steps_[index_];
      value_[index_] = client_.value();
      if (!s.write && (client_.value() & s.expect_mask) != s.expect) {
        state_ = State::kFailed;
        return state_;
      }
      outcome_[index_] = StepOutcome::kDone;
      ++index_;
      client_.reset();
      break;
    }
    case SdoClient::State::kIdle:
      break;
    case SdoClient::State::kAborted: {
      const SdoStep& s = steps_[index_];
      const std::uint32_t a = client_.abort_code();
      const bool refused = a == abort_code::kReadOnly || a == abort_code::kUnsupportedAccess ||
                           a == abort_code::kValueRange || a == abort_code::kValueTooHigh ||
                           a == abort_code::kValueTooLow;
      if ((s.flags & step_flag::kOptional) != 0 && is_absent(a)) {
        skip(StepOutcome::kAbsent);
      } else if ((s.flags & step_flag::kRefusalOk) != 0 && refused) {
        skip(StepOutcome::kRefused);
      } else {
        state_ = State::kFailed;
        return state_;
      }
      break;
    }
    default:
      state_ = State::kFailed;
      return state_;
  }
  if (index_ >= count_) {
    state_ = State::kDone;
    return state_;
  }
  const SdoStep& s = steps_[index_];
  const Result r = s.write ? client_.write(node_, s.index, s.sub, s.value, s.size, now_us, tx)
                           : client_.read(node_, s.index, s.sub, now_us, tx);
  if (r != Result::kOk) {
    state_ = State::kFailed;
    return state_;
  }
  send = true;
  return state_;
}

void SdoSequencer::skip(StepOutcome why) noexcept {
  const std::uint8_t group = steps_[index_].group;
  value_[index_] = client_.abort_code();
  outcome_[index_++] = why;
  client_.reset();
  if (group == 0) return;
  for (; index_ < count_ && steps_[index_].group == group; ++index_)
    outcome_[index_] = StepOutcome::kSkipped;
}

// ---- HeartbeatMonitor ----

void HeartbeatMonitor::configure(std::uint8_t node, std::uint32_t timeout_us) noexcept {
  node_ = node;
  timeout_us_ = timeout_us;
  seen_ = booted_ = false;
  state_ = NmtState::kBootUp;
}

Result HeartbeatMonitor::on_frame(const CanFrame& f, std::uint64_t now_us) noexcept {
  if (f.id != cob::kHeartbeat + node_) return Result::kWrongId;
  Heartbeat h;
  const Result r = decode_heartbeat(f, h);
  if (r != Result::kOk) return r;
  state_ = h.state;
  if (h.state == NmtState::kBootUp) booted_ = true;
  seen_ = true;
  last_us_ = now_us;
  return Result::kOk;
}

bool HeartbeatMonitor::lost(std::uint64_t now_us) const noexcept {
  return seen_ && timeout_us_ != 0 && now_us > last_us_ + timeout_us_;
}

// ---- EnableSequencer ----

std::uint16_t EnableSequencer::next(std::uint16_t statusword, bool enable) noexcept {
  std::uint16_t cw = controlword::kDisableVoltage;
  switch (decode_state(statusword)) {
    case DriveState::kFault:
    case DriveState::kFaultReactionActive:
      // A fault reset acts on the rising edge of bit 7: send 0, then 0x80.
      cw = (last_ & controlword::kFaultReset) != 0 ? controlword::kDisableVoltage
                                                   : controlword::kFaultReset;
      if (decode_state(statusword) == DriveState::kFaultReactionActive) cw = 0;
      break;
    case DriveState::kSwitchOnDisabled:
      cw = enable ? controlword::kShutdown : controlword::kDisableVoltage;
      break;
    case DriveState::kReadyToSwitchOn:
      cw = enable ? controlword::kSwitchOn : controlword::kDisableVoltage;
      break;
    case DriveState::kSwitchedOn:
      cw = enable ? controlword::kEnableOperation : controlword::kDisableVoltage;
      break;
    case DriveState::kOperationEnabled:
      cw = enable ? controlword::kEnableOperation : controlword::kDisableVoltage;
      break;
    case DriveState::kQuickStopActive:
      cw = controlword::kQuickStop;  // let the ramp finish (T12)
      break;
    default:
      cw = controlword::kDisableVoltage;
      break;
  }
  last_ = cw;
  return cw;
}

bool EnableSequencer::reached(std::uint16_t statusword, bool enable) const noexcept {
  const DriveState s = decode_state(statusword);
  return enable ? s == DriveState::kOperationEnabled : s == DriveState::kSwitchOnDisabled;
}

}  // namespace tissueq::firmware_if
