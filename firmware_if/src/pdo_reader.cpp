#include "tissueq/firmware_if/pdo_reader.hpp"

#include "tissueq/firmware_if/cia402.hpp"

namespace tissueq::firmware_if {

void PdoReader::start(std::uint8_t node, std::uint8_t mask) noexcept {
  pdos_ = {};
  node_ = node;
  mask_ = mask;
  pdo_ = 0;
  mapping_ = false;
  sub_ = 1;
  client_.reset();
  state_ = State::kRunning;
  skip_unread();
}

void PdoReader::skip_unread() noexcept {
  while (pdo_ < pdos_.size() && (mask_ & (1u << pdo_)) == 0) ++pdo_;
  if (pdo_ >= pdos_.size()) state_ = State::kDone;
}

std::uint16_t PdoReader::index() const noexcept {
  const bool rx = pdo_ < 4;
  const auto n = static_cast<std::uint16_t>(pdo_ % 4);
  if (mapping_) return static_cast<std::uint16_t>((rx ? od::kRpdoMapping : od::kTpdoMapping) + n);
  return static_cast<std::uint16_t>((rx ? od::kRpdoComm : od::kTpdoComm) + n);
}

// Order per PDO: comm sub 1, comm sub 2, mapping sub 0, entries 1..count.
void PdoReader::advance() noexcept {
  const PdoInfo& p = pdos_[pdo_];
  if (!mapping_ && sub_ == 1 && p.present) {
    sub_ = 2;
    return;
  }
  if (!mapping_ && p.present) {
    mapping_ = true;
    sub_ = 0;
    return;
  }
  if (mapping_ && sub_ < p.count) {
    ++sub_;
    return;
  }
  ++pdo_;
  mapping_ = false;
  sub_ = 1;
  skip_unread();
}

PdoReader::State PdoReader::step(const CanFrame* rx, std::uint64_t now_us, CanFrame& tx,
                                 bool& send) noexcept {
  send = false;
  if (state_ != State::kRunning) return state_;
  if (rx != nullptr) client_.on_frame(*rx);
  client_.on_tick(now_us, tx, send);
  if (send) return state_;  // the timeout's abort goes out; fail on the next call
  PdoInfo& p = pdos_[pdo_];
  switch (client_.state()) {
    case SdoClient::State::kBusy:
      return state_;
    case SdoClient::State::kDone: {
      const std::uint32_t v = client_.value();
      if (!mapping_ && sub_ == 1) {
        p.present = true;
        p.cob_id = v;
      } else if (!mapping_) {
        p.transmission = static_cast<std::uint8_t>(v);
      } else if (sub_ == 0) {
        p.count = static_cast<std::uint8_t>(v > 8 ? 8 : v);
      } else {
        p.entries[sub_ - 1u] = v;
      }
      client_.reset();
      advance();
      break;
    }
    case SdoClient::State::kAborted:
      // A PDO that does not exist is absent; an absent transmission type is
      // tolerated (CiA 301 makes sub 2 mandatory, but only sub 1 decides).
      if (!mapping_ && is_absent(client_.abort_code())) {
        if (sub_ == 1) p.present = false;
        client_.reset();
        advance();
        break;
      }
      state_ = State::kFailed;
      return state_;
    case SdoClient::State::kIdle:
      break;
    default:
      state_ = State::kFailed;
      return state_;
  }
  if (state_ != State::kRunning) return state_;
  if (client_.read(node_, index(), sub_, now_us, tx) != Result::kOk) {
    state_ = State::kFailed;
    return state_;
  }
  send = true;
  return state_;
}

}  // namespace tissueq::firmware_if
