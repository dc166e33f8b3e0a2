#pragma once
// Reads a drive's PDO set back by SDO (master side, start-up): for RPDO1..4
// and TPDO1..4 the COB-ID (sub 1), the transmission type (sub 2), the mapping's
// sub 0 and its entries. A PDO whose communication object does not exist
// (0x06020000 / 0x06090011) is reported absent; any other abort fails with the
// object and code. One transfer at a time. Pure, noexcept, fixed-size,
// real-time safe (bounded: at most 8 x 11 transfers).
#include <array>
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"
#include "tissueq/firmware_if/master.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"

namespace tissueq::firmware_if {

struct PdoInfo {
  bool present = false;
  std::uint32_t cob_id = 0;  // raw sub 1 (bit 31 invalid, bit 30 no RTR)
  std::uint8_t transmission = 0;
  std::uint8_t count = 0;
  std::array<std::uint32_t, 8> entries{};
  bool valid() const noexcept { return present && (cob_id & 0x80000000u) == 0; }
};

class PdoReader {
 public:
  enum class State : std::uint8_t { kIdle, kRunning, kDone, kFailed };
  explicit PdoReader(std::uint32_t timeout_us = 100000) noexcept : client_(timeout_us) {}
  // Reads the PDOs whose bit is set in `mask` (bit 0..3 RPDO1..4, bit 4..7
  // TPDO1..4); the others stay absent.
  void start(std::uint8_t node, std::uint8_t mask = 0xFF) noexcept;
  // As SdoSequencer::step: feed the node's SDO answer (or nullptr), send `tx`
  // when `send` comes back true.
  State step(const CanFrame* rx, std::uint64_t now_us, CanFrame& tx, bool& send) noexcept;
  State state() const noexcept { return state_; }
  // n = 1..4.
  const PdoInfo& rpdo(int n) const noexcept { return pdos_[static_cast<std::size_t>(n - 1)]; }
  const PdoInfo& tpdo(int n) const noexcept { return pdos_[static_cast<std::size_t>(n + 3)]; }
  // When kFailed: the object read and the abort code (0x05040000: timeout).
  std::uint16_t failed_index() const noexcept { return index(); }
  std::uint8_t failed_sub() const noexcept { return sub_; }
  std::uint32_t abort_code() const noexcept { return client_.abort_code(); }

 private:
  std::uint16_t index() const noexcept;  // the object of the current read
  void advance() noexcept;
  void skip_unread() noexcept;  // past the PDOs outside the mask
  SdoClient client_;
  std::array<PdoInfo, 8> pdos_{};  // RPDO1..4, TPDO1..4
  std::uint8_t node_ = 0;
  std::uint8_t mask_ = 0xFF;  // PDOs to read (bit 0..3 RPDO1..4, 4..7 TPDO1..4)
  std::uint8_t pdo_ = 0;      // 0..7
  bool mapping_ = false;      // reading the mapping object (else communication)
  std::uint8_t sub_ = 1;      // sub-index being read
  State state_ = State::kIdle;
};

}  // namespace tissueq::firmware_if
