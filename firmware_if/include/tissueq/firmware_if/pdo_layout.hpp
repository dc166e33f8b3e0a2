#pragma once
// A PDO's layout as the drive maps it: (object, byte offset, length) per
// mapped entry, built from the mapping read back at start-up (CiA 301
// 0x1600.. / 0x1A00..: entries 0xIIIISSLL). The cycle encodes RPDOs and
// decodes TPDOs by this layout, not by an assumed one, so a drive whose fixed
// mapping carries the cycle's objects in another PDO or at other offsets works
// as it is. Fixed-size, pure, noexcept, allocation-free, real-time safe.
#include <array>
#include <cstdint>

#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/frame.hpp"

namespace tissueq::firmware_if {

struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t offset = 0;  // bytes from the start of the PDO
  std::uint8_t size = 0;    // bytes, 1..8
};

struct PdoLayout {
  std::uint16_t cob_id = 0;  // 11-bit identifier (COB-ID bits 0..10)
  std::uint8_t count = 0;    // mapped entries
  std::uint8_t len = 0;      // bytes, <= 8
  std::array<PdoEntry, 8> entries{};
};

// Builds `out` from a mapping: `count` entries 0xIIIISSLL. kOk; kBadValue for
// count > 8, an entry whose length is 0 or not whole bytes, or a total above 8
// bytes (out untouched then).
Result layout_from_mapping(std::uint32_t cob_id, const std::uint32_t* entries, std::size_t count,
                           PdoLayout& out) noexcept;
// The entry mapping (index, sub) with exactly `size` bytes, or nullptr.
const PdoEntry* find_entry(const PdoLayout& l, std::uint16_t index, std::uint8_t sub,
                           std::uint8_t size) noexcept;
// True when the layout carries controlword 0x6040 (2 bytes) and target position
// 0x607A (4 bytes) / statusword 0x6041 (2 bytes) and position actual 0x6064 (4).
bool carries_csp_command(const PdoLayout& l) noexcept;
bool carries_csp_feedback(const PdoLayout& l) noexcept;
// The default CSP layouts (docs/protocol.md): RPDO1 0x200 + node = 6040, 607A;
// TPDO1 0x180 + node = 6041, 6064 (6 bytes each).
PdoLayout default_rpdo1(std::uint8_t node) noexcept;
PdoLayout default_tpdo1(std::uint8_t node) noexcept;

// An RPDO of layout `l`: controlword and target at their offsets, every other
// mapped byte 0. kOk; kBadValue when the layout does not carry both (out
// untouched). With default_rpdo1 the bytes equal encode_rpdo1's.
Result encode_csp_rpdo(const PdoLayout& l, std::uint16_t controlword, std::int32_t target,
                       CanFrame& out) noexcept;
// A TPDO of layout `l` into `out` (node = cob_id & 0x7F). kOk; kNotCanopen
// (remote / extended / error frame), kWrongId (id != cob_id), kBadLength (len
// != l.len), kBadValue (the layout lacks statusword or position actual).
Result decode_csp_tpdo(const PdoLayout& l, const CanFrame& f, CspFeedback& out) noexcept;

}  // namespace tissueq::firmware_if
