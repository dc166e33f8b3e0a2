#include "tissueq/hal_can/bus_scanner.hpp"

namespace tissueq::hal_can {

namespace {

struct Obj {
  std::uint16_t index;
  std::uint8_t sub;
};
// The objects read from every found node before its PDO objects.
constexpr Obj kPlan[] = {{0x1000, 0}, {0x1018, 0}, {0x1018, 1}, {0x1018, 2},
                         {0x1018, 3}, {0x1018, 4}, {0x1008, 0}, {0x6502, 0},
                         {0x6060, 0}, {0x6061, 0}, {0x6041, 0}, {0x1017, 0},
                         {0x1016, 0}, {0x1016, 1}, {0x60C2, 1}, {0x60C2, 2}};
constexpr std::uint16_t kPlanLen = sizeof kPlan / sizeof kPlan[0];
constexpr std::uint8_t kCommSubs[] = {1, 2, 5};
constexpr std::uint16_t kCommLen = 8 * 3;
constexpr std::uint16_t kMapBase = kPlanLen + kCommLen;
static_assert(NodeReport::kMaxReads >= kPlanLen + kCommLen + 8 * 9);
constexpr std::size_t kMaxProbes = 16;

std::uint16_t pdo_object(std::uint16_t base, unsigned i) {
  // i = 0..7: RPDO 1..4 then TPDO 1..4 (base 0x1400 communication, 0x1600 mapping).
  return static_cast<std::uint16_t>(base + (i < 4 ? i : 0x400 + i - 4));
}

}  // namespace

const char* to_string(ReadStatus s) noexcept {
  switch (s) {
    case ReadStatus::kOk:
      return "ok";
    case ReadStatus::kAborted:
      return "aborted";
    case ReadStatus::kTimedOut:
      return "timeout";
    case ReadStatus::kProtocolError:
      return "protocol_error";
    default:
      return "not_read";
  }
}

const char* to_string(BusScanner::Phase p) noexcept {
  switch (p) {
    case BusScanner::Phase::kListen:
      return "listen";
    case BusScanner::Phase::kProbe:
      return "probe";
    case BusScanner::Phase::kRead:
      return "read";
    case BusScanner::Phase::kDone:
      return "done";
    default:
      return "idle";
  }
}

const ObjectRead* NodeReport::find(std::uint16_t index, std::uint8_t sub) const noexcept {
  for (std::size_t i = 0; i < read_count; ++i)
    if (reads[i].index == index && reads[i].sub == sub) return &reads[i];
  return nullptr;
}

bool NodeReport::value(std::uint16_t index, std::uint8_t sub, std::uint32_t& v) const noexcept {
  const ObjectRead* r = find(index, sub);
  if (r == nullptr || r->status != ReadStatus::kOk) return false;
  v = r->value;
  return true;
}

bool BusScanner::configure(const ScanOptions& opt) noexcept {
  if (opt.max_parallel < 1 || opt.max_parallel > 16 || opt.probe_timeout_us == 0 ||
      opt.sdo_timeout_us == 0 || opt.nodes[0] || opt.give_up_after == 0)
    return false;
  opt_ = opt;
  bool any = false;
  for (bool b : opt_.nodes) any = any || b;
  if (!any)
    for (std::size_t n = 1; n <= 127; ++n) opt_.nodes[n] = true;
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    nodes_[n] = NodeState{};
    nodes_[n].report.node = static_cast<std::uint8_t>(n);
  }
  phase_ = Phase::kIdle;
  return true;
}

void BusScanner::begin(std::uint64_t now_us) noexcept {
  listen_end_us_ = now_us + opt_.listen_us;
  phase_ = Phase::kListen;
}

std::size_t BusScanner::found() const noexcept {
  std::size_t k = 0;
  for (std::size_t n = 1; n <= 127; ++n) k += nodes_[n].present ? 1 : 0;
  return k;
}

const NodeReport& BusScanner::report(std::size_t i) const noexcept {
  for (std::size_t n = 1; n <= 127; ++n) {
    if (!nodes_[n].present) continue;
    if (i-- == 0) return nodes_[n].report;
  }
  return nodes_[0].report;  // out of range: an empty report of node 0
}

const NodeReport* BusScanner::node(std::uint8_t n) const noexcept {
  return n >= 1 && n <= 127 && nodes_[n].present ? &nodes_[n].report : nullptr;
}

std::size_t BusScanner::silent() const noexcept {
  std::size_t k = 0;
  for (std::size_t n = 1; n <= 127; ++n) k += nodes_[n].probed && !nodes_[n].present ? 1 : 0;
  return k;
}

void BusScanner::on_frame(const fi::CanFrame& f, std::uint64_t now_us) noexcept {
  const fi::FrameClass c = fi::classify(f);
  if (c.node == 0 || c.node > 127) return;
  NodeState& s = nodes_[c.node];
  NodeReport& r = s.report;
  if (c.kind == fi::FrameKind::kHeartbeat) {
    fi::Heartbeat h;
    if (fi::decode_heartbeat(f, h) != fi::Result::kOk) return;
    s.present = true;
    r.last_state = h.state;
    if (h.state == fi::NmtState::kBootUp) {
      r.heard_bootup = true;
      return;
    }
    if (r.heard_heartbeat)
      r.heartbeat_interval_us = static_cast<std::uint32_t>(now_us - s.last_hb_us);
    r.heard_heartbeat = true;
    ++r.heartbeats;
    s.last_hb_us = now_us;
  } else if (c.kind == fi::FrameKind::kEmcy) {
    fi::Emcy e;
    if (fi::decode_emcy(f, e) != fi::Result::kOk) return;
    r.last_emcy = e.code;
    ++r.emcies;
  } else if (c.kind == fi::FrameKind::kSdoResponse && (s.probing || s.reading)) {
    if (s.sdo.state() != fi::SdoUpload::State::kBusy) return;
    bool send = false;
    fi::CanFrame tx;
    const auto st = s.sdo.on_frame(f, now_us, tx, send);
    if (send) {
      s.tx = tx;
      s.pending = true;
    }
    if (st != fi::SdoUpload::State::kBusy) record(s);
  }
}

// The finished transfer into the node's report (and what it means for the plan).
void BusScanner::record(NodeState& s) noexcept {
  NodeReport& r = s.report;
  const fi::SdoUpload& u = s.sdo;
  const bool timeout = u.state() == fi::SdoUpload::State::kTimedOut;
  if (s.probing) {
    s.probing = false;
    if (timeout) return;  // nobody there
    s.present = true;
  }
  if (!timeout) r.answered_sdo = true;
  s.timeouts_in_row = timeout ? static_cast<std::uint8_t>(s.timeouts_in_row + 1) : 0;
  if (r.read_count >= r.reads.size()) return;
  ObjectRead& o = r.reads[r.read_count++];
  o = ObjectRead{};
  o.index = s.cur_index;
  o.sub = s.cur_sub;
  switch (u.state()) {
    case fi::SdoUpload::State::kDone:
      o.status = ReadStatus::kOk;
      o.value = u.value();
      o.size = static_cast<std::uint8_t>(u.total() > 255 ? 255 : u.total());
      break;
    case fi::SdoUpload::State::kAborted:
      o.status = ReadStatus::kAborted;
      o.abort_code = u.abort_code();
      break;
    case fi::SdoUpload::State::kTimedOut:
      o.status = ReadStatus::kTimedOut;
      o.abort_code = u.abort_code();
      break;
    default:
      o.status = ReadStatus::kProtocolError;
      break;
  }
  if (o.status == ReadStatus::kOk && o.index == 0x1008) {
    for (std::size_t i = 0; i < u.size(); ++i)
      r.device_name[i] = u.data()[i] == 0 ? ' ' : static_cast<char>(u.data()[i]);
    r.device_name[u.size()] = '\0';
    r.device_name_truncated = u.truncated();
  }
  if (s.step >= kMapBase && o.sub == 0)  // a mapping's sub 0: how many entries follow
    s.map_count = o.status == ReadStatus::kOk ? static_cast<std::uint8_t>(o.value) : 0;
  if (s.timeouts_in_row >= opt_.give_up_after) r.gave_up = true;
}

bool BusScanner::next_object(NodeState& s, std::uint16_t& index, std::uint8_t& sub) noexcept {
  while (s.step < kMapBase + 8) {
    if (s.step < kPlanLen) {
      const Obj o = kPlan[s.step++];
      if (o.index == 0x1000 && s.report.find(0x1000, 0) != nullptr) continue;  // the probe's
      index = o.index;
      sub = o.sub;
      return true;
    }
    if (s.step < kMapBase) {
      const unsigned k = s.step++ - kPlanLen;
      index = pdo_object(0x1400, k / 3);
      sub = kCommSubs[k % 3];
      return true;
    }
    const unsigned m = s.step - kMapBase;
    index = pdo_object(0x1600, m);
    if (s.map_sub == 0) {
      s.map_sub = 1;
      s.map_count = 0;
      sub = 0;
      return true;
    }
    if (s.map_sub <= s.map_count && s.map_sub <= 8) {
      sub = s.map_sub++;
      return true;
    }
    ++s.step;
    s.map_sub = 0;
  }
  return false;
}

// Starts the node's next read; false (and the node done) when none is left.
bool BusScanner::start_next(NodeState& s, std::uint64_t now_us, fi::Outbox& out) noexcept {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  if (s.report.gave_up || !next_object(s, index, sub)) {
    s.done = true;
    s.reading = false;
    return false;
  }
  s.sdo.reset();
  s.sdo.set_timeout(opt_.sdo_timeout_us);
  fi::CanFrame tx;
  if (s.sdo.start(s.report.node, index, sub, now_us, tx) != fi::Result::kOk) {
    s.done = true;
    s.reading = false;
    return false;
  }
  s.cur_index = index;
  s.cur_sub = sub;
  out.push(tx);
  return true;
}

void BusScanner::step_probe(std::uint64_t now_us, fi::Outbox& out) noexcept {
  std::size_t outstanding = 0;
  bool left = false;
  for (std::size_t n = 1; n <= 127; ++n) {
    NodeState& s = nodes_[n];
    if (!s.probing) continue;
    fi::CanFrame abort;
    bool send = false;  // a probe's timeout abort is not sent: nobody is there to hear it
    if (s.sdo.on_tick(now_us, abort, send) != fi::SdoUpload::State::kBusy)
      record(s);
    else
      ++outstanding;
  }
  for (std::size_t n = 1; n <= 127; ++n) {
    NodeState& s = nodes_[n];
    if (!opt_.nodes[n] || s.present || s.probed) continue;
    if (outstanding >= kMaxProbes || out.size() >= fi::Outbox::kCapacity) {
      left = true;
      break;
    }
    fi::CanFrame tx;
    s.sdo.reset();
    s.sdo.set_timeout(opt_.probe_timeout_us);
    if (s.sdo.start(static_cast<std::uint8_t>(n), 0x1000, 0, now_us, tx) != fi::Result::kOk)
      continue;
    s.probed = s.probing = true;
    s.cur_index = 0x1000;
    s.cur_sub = 0;
    out.push(tx);
    ++outstanding;
  }
  if (outstanding == 0 && !left) phase_ = Phase::kRead;
}

void BusScanner::step_read(std::uint64_t now_us, fi::Outbox& out) noexcept {
  std::size_t active = 0;
  for (std::size_t n = 1; n <= 127; ++n) {
    NodeState& s = nodes_[n];
    if (!s.reading) continue;
    if (s.pending) {
      out.push(s.tx);
      s.pending = false;
    }
    fi::CanFrame abort;
    bool send = false;
    if (s.sdo.state() == fi::SdoUpload::State::kBusy &&
        s.sdo.on_tick(now_us, abort, send) != fi::SdoUpload::State::kBusy) {
      if (send) out.push(abort);
      record(s);
    }
    if (s.sdo.state() != fi::SdoUpload::State::kBusy) start_next(s, now_us, out);
    active += s.reading ? 1 : 0;
  }
  bool waiting = false;
  for (std::size_t n = 1; n <= 127; ++n) {
    NodeState& s = nodes_[n];
    if (!s.present || !opt_.nodes[n] || s.reading || s.done) continue;
    if (active >= opt_.max_parallel) {
      waiting = true;
      break;
    }
    s.reading = true;
    if (start_next(s, now_us, out)) ++active;
  }
  if (active == 0 && !waiting) phase_ = Phase::kDone;
}

BusScanner::Phase BusScanner::step(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (phase_ == Phase::kListen && now_us >= listen_end_us_) phase_ = Phase::kProbe;
  if (phase_ == Phase::kProbe) step_probe(now_us, out);
  if (phase_ == Phase::kRead) step_read(now_us, out);
  return phase_;
}

}  // namespace tissueq::hal_can
