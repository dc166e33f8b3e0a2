#include "tissueq/firmware_if/sdo_upload.hpp"

#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

namespace {
// Command bytes (CiA 301 7.2.4.3): bits 7..5 the command specifier.
constexpr std::uint8_t kScsSegment = 0;   // upload segment response
constexpr std::uint8_t kScsInitiate = 2;  // initiate upload response
constexpr std::uint8_t kCsAbort = 4;
constexpr std::uint8_t kCcsSegment = 3;  // upload segment request

void head(CanFrame& out, std::uint8_t node, std::uint8_t cmd, std::uint16_t index,
          std::uint8_t sub) noexcept {
  out = CanFrame{};
  out.id = cob::kSdoRx + node;
  out.len = 8;
  out.data[0] = cmd;
  put_u16(out.data + 1, index);
  out.data[3] = sub;
}
}  // namespace

Result SdoUpload::start(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                        std::uint64_t now_us, CanFrame& out) noexcept {
  if (state_ == State::kBusy || !valid_node(node)) return Result::kBadValue;
  node_ = node;
  index_ = index;
  sub_ = sub;
  segmented_ = false;
  toggle_ = 0;
  indicated_ = 0;
  kept_ = total_ = 0;
  abort_ = 0;
  data_ = {};
  head(out, node, static_cast<std::uint8_t>(kScsInitiate << 5), index, sub);  // 0x40
  deadline_us_ = now_us + timeout_us_;
  state_ = State::kBusy;
  return Result::kOk;
}

std::uint32_t SdoUpload::value() const noexcept {
  return get_u32(data_.data());
}

void SdoUpload::keep(const std::uint8_t* p, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (kept_ < kMaxBytes) data_[kept_++] = p[i];
    ++total_;
  }
}

void SdoUpload::abort(std::uint32_t code, CanFrame& out, bool& send) noexcept {
  head(out, node_, static_cast<std::uint8_t>(kCsAbort << 5), index_, sub_);
  put_u32(out.data + 4, code);
  send = true;
  abort_ = code;
  state_ = State::kAborted;
}

void SdoUpload::request_segment(CanFrame& out, std::uint64_t now_us) noexcept {
  out = CanFrame{};
  out.id = cob::kSdoRx + node_;
  out.len = 8;
  out.data[0] = static_cast<std::uint8_t>((kCcsSegment << 5) | (toggle_ << 4));  // 0x60 / 0x70
  deadline_us_ = now_us + timeout_us_;
}

SdoUpload::State SdoUpload::on_initiate(const CanFrame& f, std::uint64_t now_us, CanFrame& out,
                                        bool& send) noexcept {
  const std::uint8_t b = f.data[0];
  if (get_u16(f.data + 1) != index_ || f.data[3] != sub_ || (b & 0x10) != 0) {
    state_ = State::kProtocolError;
    return state_;
  }
  if ((b & 0x02) != 0) {  // e = 1: expedited, n unused bytes when s = 1
    const std::size_t n = (b & 0x01) != 0 ? 4u - ((b >> 2) & 0x03) : 4u;
    keep(f.data + 4, n);
    state_ = State::kDone;
    return state_;
  }
  segmented_ = true;
  indicated_ = (b & 0x01) != 0 ? get_u32(f.data + 4) : 0;
  request_segment(out, now_us);
  send = true;
  return state_;
}

SdoUpload::State SdoUpload::on_segment(const CanFrame& f, std::uint64_t now_us, CanFrame& out,
                                       bool& send) noexcept {
  const std::uint8_t b = f.data[0];
  if (((b >> 4) & 1) != toggle_) {
    abort(abort_code::kToggleBit, out, send);
    return state_;
  }
  const std::size_t n = 7u - ((b >> 1) & 0x07);
  keep(f.data + 1, n);
  if ((b & 0x01) != 0) {  // c = 1: the last segment
    state_ = State::kDone;
    return state_;
  }
  if (total_ >= kMaxTotal) {
    abort(kOutOfMemory, out, send);
    return state_;
  }
  toggle_ ^= 1;
  request_segment(out, now_us);
  send = true;
  return state_;
}

SdoUpload::State SdoUpload::on_frame(const CanFrame& f, std::uint64_t now_us, CanFrame& out,
                                     bool& send) noexcept {
  send = false;
  if (state_ != State::kBusy || f.flags != 0 || f.id != cob::kSdoTx + node_) return state_;
  if (f.len != 8) {
    state_ = State::kProtocolError;
    return state_;
  }
  const std::uint8_t cs = f.data[0] >> 5;
  if (cs == kCsAbort) {
    abort_ = get_u32(f.data + 4);
    state_ = State::kAborted;
    return state_;
  }
  if (!segmented_ && cs == kScsInitiate) return on_initiate(f, now_us, out, send);
  if (segmented_ && cs == kScsSegment) return on_segment(f, now_us, out, send);
  state_ = State::kProtocolError;
  return state_;
}

SdoUpload::State SdoUpload::on_tick(std::uint64_t now_us, CanFrame& out, bool& send) noexcept {
  send = false;
  if (state_ == State::kBusy && now_us >= deadline_us_) {
    abort(abort_code::kTimeout, out, send);
    state_ = State::kTimedOut;
  }
  return state_;
}

}  // namespace tissueq::firmware_if
