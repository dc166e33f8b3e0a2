#include "tissueq/firmware_if/codec.hpp"

namespace tissueq::firmware_if {

const char* to_string(Result r) noexcept {
  switch (r) {
    case Result::kOk:
      return "ok";
    case Result::kWrongId:
      return "wrong_id";
    case Result::kBadLength:
      return "bad_length";
    case Result::kReservedBits:
      return "reserved_bits";
    case Result::kBadValue:
      return "bad_value";
    case Result::kNotCanopen:
      return "not_canopen";
    case Result::kUnsupported:
      return "unsupported";
    case Result::kCount:
      break;
  }
  return "unknown";
}

namespace {

bool plain(const CanFrame& f) noexcept {
  return f.flags == 0 && f.id <= 0x7FF;
}

void start(CanFrame& out, std::uint32_t id, std::uint8_t len) noexcept {
  out = CanFrame{};
  out.id = id;
  out.len = len;
}

bool valid_nmt_command(std::uint8_t c) noexcept {
  return c == 0x01 || c == 0x02 || c == 0x80 || c == 0x81 || c == 0x82;
}

bool valid_nmt_state(std::uint8_t s) noexcept {
  return s == 0x00 || s == 0x04 || s == 0x05 || s == 0x7F;
}

}  // namespace

FrameClass classify(const CanFrame& f) noexcept {
  FrameClass c;
  if (!plain(f)) return c;
  const std::uint32_t fn = f.id & 0x780;
  const auto node = static_cast<std::uint8_t>(f.id & 0x7F);
  if (f.id == cob::kNmt) {
    c.kind = FrameKind::kNmt;
    return c;
  }
  if (f.id == cob::kSync) {
    c.kind = FrameKind::kSync;
    return c;
  }
  if (node == 0) return c;
  c.node = node;
  switch (fn) {
    case 0x080:
      c.kind = FrameKind::kEmcy;
      break;
    case 0x180:
    case 0x280:
    case 0x380:
    case 0x480:
      c.kind = FrameKind::kTpdo;
      c.pdo = static_cast<std::uint8_t>(((fn - 0x180) >> 8) + 1);
      break;
    case 0x200:
    case 0x300:
    case 0x400:
    case 0x500:
      c.kind = FrameKind::kRpdo;
      c.pdo = static_cast<std::uint8_t>(((fn - 0x200) >> 8) + 1);
      break;
    case 0x580:
      c.kind = FrameKind::kSdoResponse;
      break;
    case 0x600:
      c.kind = FrameKind::kSdoRequest;
      break;
    case 0x700:
      c.kind = FrameKind::kHeartbeat;
      break;
    default:
      c.node = 0;
      break;
  }
  return c;
}

Result encode_nmt(const Nmt& m, CanFrame& out) noexcept {
  if (!valid_nmt_command(static_cast<std::uint8_t>(m.command)) || m.node > 127) {
    return Result::kBadValue;
  }
  start(out, cob::kNmt, 2);
  out.data[0] = static_cast<std::uint8_t>(m.command);
  out.data[1] = m.node;
  return Result::kOk;
}

Result decode_nmt(const CanFrame& f, Nmt& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  if (f.id != cob::kNmt) return Result::kWrongId;
  if (f.len != 2) return Result::kBadLength;
  if (!valid_nmt_command(f.data[0]) || f.data[1] > 127) return Result::kBadValue;
  out.command = static_cast<NmtCommand>(f.data[0]);
  out.node = f.data[1];
  return Result::kOk;
}

Result encode_sync(const Sync& m, CanFrame& out) noexcept {
  if (m.counter > 240) return Result::kBadValue;
  start(out, cob::kSync, m.counter == 0 ? 0 : 1);
  out.data[0] = m.counter;
  return Result::kOk;
}

Result decode_sync(const CanFrame& f, Sync& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  if (f.id != cob::kSync) return Result::kWrongId;
  if (f.len > 1) return Result::kBadLength;
  // CiA 301: the counter runs 1..240; 0 and 241..255 are reserved.
  if (f.len == 1 && (f.data[0] == 0 || f.data[0] > 240)) return Result::kBadValue;
  out.counter = f.len == 1 ? f.data[0] : 0;
  return Result::kOk;
}

Result encode_emcy(const Emcy& m, CanFrame& out) noexcept {
  if (!valid_node(m.node)) return Result::kBadValue;
  start(out, cob::kEmcy + m.node, 8);
  put_u16(out.data, m.code);
  out.data[2] = m.error_register;
  for (int i = 0; i < 5; ++i) out.data[3 + i] = m.vendor[i];
  return Result::kOk;
}

Result decode_emcy(const CanFrame& f, Emcy& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  const FrameClass c = classify(f);
  if (c.kind != FrameKind::kEmcy) return Result::kWrongId;
  if (f.len != 8) return Result::kBadLength;
  out.node = c.node;
  out.code = get_u16(f.data);
  out.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out.vendor[i] = f.data[3 + i];
  return Result::kOk;
}

Result encode_heartbeat(const Heartbeat& m, CanFrame& out) noexcept {
  if (!valid_node(m.node) || !valid_nmt_state(static_cast<std::uint8_t>(m.state))) {
    return Result::kBadValue;
  }
  start(out, cob::kHeartbeat + m.node, 1);
  out.data[0] = static_cast<std::uint8_t>(m.state);
  return Result::kOk;
}

Result decode_heartbeat(const CanFrame& f, Heartbeat& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  const FrameClass c = classify(f);
  if (c.kind != FrameKind::kHeartbeat) return Result::kWrongId;
  if (f.len != 1) return Result::kBadLength;
  // Bit 7 is the node-guarding toggle bit; a heartbeat producer sends it as 0.
  if ((f.data[0] & 0x80) != 0) return Result::kReservedBits;
  if (!valid_nmt_state(f.data[0])) return Result::kBadValue;
  out.node = c.node;
  out.state = static_cast<NmtState>(f.data[0]);
  return Result::kOk;
}

Result encode_pdo(const Pdo& m, CanFrame& out) noexcept {
  if (!valid_node(m.node) || m.number < 1 || m.number > 4 || m.len > 8) return Result::kBadValue;
  start(out, (m.transmit ? cob::tpdo(m.number) : cob::rpdo(m.number)) + m.node, m.len);
  for (int i = 0; i < m.len; ++i) out.data[i] = m.data[i];
  return Result::kOk;
}

Result decode_pdo(const CanFrame& f, Pdo& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  const FrameClass c = classify(f);
  if (c.kind != FrameKind::kTpdo && c.kind != FrameKind::kRpdo) return Result::kWrongId;
  if (f.len > 8) return Result::kBadLength;
  out.node = c.node;
  out.number = c.pdo;
  out.transmit = c.kind == FrameKind::kTpdo;
  out.len = f.len;
  for (int i = 0; i < 8; ++i) out.data[i] = i < f.len ? f.data[i] : 0;
  return Result::kOk;
}

Result encode_rpdo1(const CspCommand& m, CanFrame& out) noexcept {
  if (!valid_node(m.node)) return Result::kBadValue;
  start(out, cob::kRpdo1 + m.node, 6);
  put_u16(out.data, m.controlword);
  put_u32(out.data + 2, static_cast<std::uint32_t>(m.target_position));
  return Result::kOk;
}

Result decode_rpdo1(const CanFrame& f, CspCommand& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  const FrameClass c = classify(f);
  if (c.kind != FrameKind::kRpdo || c.pdo != 1) return Result::kWrongId;
  if (f.len != 6) return Result::kBadLength;
  out.node = c.node;
  out.controlword = get_u16(f.data);
  out.target_position = static_cast<std::int32_t>(get_u32(f.data + 2));
  return Result::kOk;
}

Result encode_tpdo1(const CspFeedback& m, CanFrame& out) noexcept {
  if (!valid_node(m.node)) return Result::kBadValue;
  start(out, cob::kTpdo1 + m.node, 6);
  put_u16(out.data, m.statusword);
  put_u32(out.data + 2, static_cast<std::uint32_t>(m.position_actual));
  return Result::kOk;
}

Result decode_tpdo1(const CanFrame& f, CspFeedback& out) noexcept {
  if (!plain(f)) return Result::kNotCanopen;
  const FrameClass c = classify(f);
  if (c.kind != FrameKind::kTpdo || c.pdo != 1) return Result::kWrongId;
  if (f.len != 6) return Result::kBadLength;
  out.node = c.node;
  out.statusword = get_u16(f.data);
  out.position_actual = static_cast<std::int32_t>(get_u32(f.data + 2));
  return Result::kOk;
}

}  // namespace tissueq::firmware_if
