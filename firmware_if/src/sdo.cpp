#include "tissueq/firmware_if/sdo.hpp"

#include "tissueq/firmware_if/codec.hpp"

namespace tissueq::firmware_if {
namespace {

// Command byte layouts (CiA 301 7.2.4.3): bits 7..5 command specifier; for an
// initiate download request / upload response bit 4 reserved, bits 3..2 n (bytes
// NOT holding data), bit 1 e (expedited), bit 0 s (size indicated).
constexpr std::uint8_t kCcsDownload = 1, kCcsUpload = 2, kCsAbort = 4;
constexpr std::uint8_t kScsUpload = 2, kScsDownload = 3;

std::uint32_t mask_for(std::uint8_t size) noexcept {
  return size >= 4 ? 0xFFFFFFFFu : ((1u << (8 * size)) - 1u);
}

void frame_head(CanFrame& out, std::uint32_t id, std::uint8_t cmd, const Sdo& m) noexcept {
  out = CanFrame{};
  out.id = id;
  out.len = 8;
  out.data[0] = cmd;
  put_u16(out.data + 1, m.index);
  out.data[3] = m.sub;
}

std::uint8_t expedited(std::uint8_t cs, std::uint8_t size) noexcept {
  return static_cast<std::uint8_t>((cs << 5) | ((4 - size) << 2) | 0x03);
}

Result check_frame(const CanFrame& f, std::uint32_t base, std::uint8_t& node) noexcept {
  if (f.flags != 0 || f.id > 0x7FF) return Result::kNotCanopen;
  if ((f.id & 0x780) != base || (f.id & 0x7F) == 0) return Result::kWrongId;
  if (f.len != 8) return Result::kBadLength;
  node = static_cast<std::uint8_t>(f.id & 0x7F);
  return Result::kOk;
}

void read_head(const CanFrame& f, Sdo& m) noexcept {
  m.index = get_u16(f.data + 1);
  m.sub = f.data[3];
}

// Decodes an expedited initiate (download request / upload response) command
// byte; kUnsupported for segmented, kReservedBits for bit 4 or a bad n/s combo.
Result read_expedited(const CanFrame& f, Sdo& m) noexcept {
  const std::uint8_t b = f.data[0];
  if ((b & 0x10) != 0) return Result::kReservedBits;
  if ((b & 0x02) == 0) return Result::kUnsupported;  // e = 0: segmented transfer
  // e = 1, s = 0: size unspecified; CiA 301 says 4 bytes of data, n must be 0.
  if ((b & 0x01) == 0 && (b & 0x0C) != 0) return Result::kReservedBits;
  m.size = static_cast<std::uint8_t>((b & 0x01) ? 4 - ((b >> 2) & 0x03) : 4);
  const std::uint32_t raw = get_u32(f.data + 4);
  // Bytes after the data are "undefined" in CiA 301 but sent as 0 by every
  // conformant stack; we insist, so a corrupted frame is caught.
  if ((raw & ~mask_for(m.size)) != 0) return Result::kReservedBits;
  m.value = raw;
  read_head(f, m);
  return Result::kOk;
}

Result zero_tail(const CanFrame& f) noexcept {
  return get_u32(f.data + 4) == 0 ? Result::kOk : Result::kReservedBits;
}

}  // namespace

Result encode_sdo_request(std::uint8_t node, const Sdo& m, CanFrame& out) noexcept {
  if (!valid_node(node)) return Result::kBadValue;
  const std::uint32_t id = cob::kSdoRx + node;
  switch (m.command) {
    case SdoCommand::kDownloadRequest:
      if (m.size < 1 || m.size > 4) return Result::kBadValue;
      frame_head(out, id, expedited(kCcsDownload, m.size), m);
      put_u32(out.data + 4, m.value & mask_for(m.size));
      return Result::kOk;
    case SdoCommand::kUploadRequest:
      frame_head(out, id, kCcsUpload << 5, m);
      return Result::kOk;
    case SdoCommand::kAbort:
      frame_head(out, id, kCsAbort << 5, m);
      put_u32(out.data + 4, m.value);
      return Result::kOk;
    default:
      return Result::kBadValue;
  }
}

Result encode_sdo_response(std::uint8_t node, const Sdo& m, CanFrame& out) noexcept {
  if (!valid_node(node)) return Result::kBadValue;
  const std::uint32_t id = cob::kSdoTx + node;
  switch (m.command) {
    case SdoCommand::kUploadResponse:
      if (m.size < 1 || m.size > 4) return Result::kBadValue;
      frame_head(out, id, expedited(kScsUpload, m.size), m);
      put_u32(out.data + 4, m.value & mask_for(m.size));
      return Result::kOk;
    case SdoCommand::kDownloadResponse:
      frame_head(out, id, kScsDownload << 5, m);
      return Result::kOk;
    case SdoCommand::kAbort:
      frame_head(out, id, kCsAbort << 5, m);
      put_u32(out.data + 4, m.value);
      return Result::kOk;
    default:
      return Result::kBadValue;
  }
}

namespace {

// Both directions share one layout: one command specifier carries expedited
// data (download request / upload response), one only the index and sub-index
// (upload request / download response), and the abort. The other specifiers
// 0..6 are segmented or block transfers (unsupported); 7 is no command.
Result decode_sdo(const CanFrame& f, std::uint32_t cob_base, std::uint8_t data_cs,
                  SdoCommand data_cmd, std::uint8_t head_cs, SdoCommand head_cmd,
                  std::uint8_t& node, Sdo& m) noexcept {
  const Result r = check_frame(f, cob_base, node);
  if (r != Result::kOk) return r;
  const std::uint8_t cs = f.data[0] >> 5;
  m = Sdo{};
  if (cs == data_cs) {
    m.command = data_cmd;
    return read_expedited(f, m);
  }
  if (cs == head_cs || cs == kCsAbort) {
    if ((f.data[0] & 0x1F) != 0) return Result::kReservedBits;
    read_head(f, m);
    if (cs == head_cs) {
      m.command = head_cmd;
      return zero_tail(f);
    }
    m.command = SdoCommand::kAbort;
    m.value = get_u32(f.data + 4);
    return Result::kOk;
  }
  return cs == 7 ? Result::kBadValue : Result::kUnsupported;
}

}  // namespace

Result decode_sdo_request(const CanFrame& f, std::uint8_t& node, Sdo& m) noexcept {
  return decode_sdo(f, cob::kSdoRx, kCcsDownload, SdoCommand::kDownloadRequest, kCcsUpload,
                    SdoCommand::kUploadRequest, node, m);
}

Result decode_sdo_response(const CanFrame& f, std::uint8_t& node, Sdo& m) noexcept {
  return decode_sdo(f, cob::kSdoTx, kScsUpload, SdoCommand::kUploadResponse, kScsDownload,
                    SdoCommand::kDownloadResponse, node, m);
}

}  // namespace tissueq::firmware_if
