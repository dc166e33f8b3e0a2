#include "tissueq/firmware_if/pdo_layout.hpp"

#include "tissueq/firmware_if/cia402.hpp"

namespace tissueq::firmware_if {

Result layout_from_mapping(std::uint32_t cob_id, const std::uint32_t* entries, std::size_t count,
                           PdoLayout& out) noexcept {
  if (count > 8 || (count != 0 && entries == nullptr)) return Result::kBadValue;
  PdoLayout l;
  l.cob_id = static_cast<std::uint16_t>(cob_id & 0x7FF);
  std::uint32_t offset = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t bits = entries[i] & 0xFF;
    if (bits == 0 || bits % 8 != 0 || offset + bits / 8 > 8) return Result::kBadValue;
    PdoEntry& e = l.entries[i];
    e.index = static_cast<std::uint16_t>(entries[i] >> 16);
    e.sub = static_cast<std::uint8_t>(entries[i] >> 8);
    e.offset = static_cast<std::uint8_t>(offset);
    e.size = static_cast<std::uint8_t>(bits / 8);
    offset += bits / 8;
  }
  l.count = static_cast<std::uint8_t>(count);
  l.len = static_cast<std::uint8_t>(offset);
  out = l;
  return Result::kOk;
}

const PdoEntry* find_entry(const PdoLayout& l, std::uint16_t index, std::uint8_t sub,
                           std::uint8_t size) noexcept {
  for (std::size_t i = 0; i < l.count && i < l.entries.size(); ++i) {
    const PdoEntry& e = l.entries[i];
    if (e.index == index && e.sub == sub && e.size == size) return &e;
  }
  return nullptr;
}

bool carries_csp_command(const PdoLayout& l) noexcept {
  return find_entry(l, od::kControlword, 0, 2) != nullptr &&
         find_entry(l, od::kTargetPosition, 0, 4) != nullptr;
}

bool carries_csp_feedback(const PdoLayout& l) noexcept {
  return find_entry(l, od::kStatusword, 0, 2) != nullptr &&
         find_entry(l, od::kPositionActual, 0, 4) != nullptr;
}

PdoLayout default_rpdo1(std::uint8_t node) noexcept {
  const std::uint32_t m[2] = {od::map_entry(od::kControlword, 0, 16),
                              od::map_entry(od::kTargetPosition, 0, 32)};
  PdoLayout l;
  (void)layout_from_mapping(cob::kRpdo1 + node, m, 2, l);
  return l;
}

PdoLayout default_tpdo1(std::uint8_t node) noexcept {
  const std::uint32_t m[2] = {od::map_entry(od::kStatusword, 0, 16),
                              od::map_entry(od::kPositionActual, 0, 32)};
  PdoLayout l;
  (void)layout_from_mapping(cob::kTpdo1 + node, m, 2, l);
  return l;
}

Result encode_csp_rpdo(const PdoLayout& l, std::uint16_t controlword, std::int32_t target,
                       CanFrame& out) noexcept {
  const PdoEntry* cw = find_entry(l, od::kControlword, 0, 2);
  const PdoEntry* tp = find_entry(l, od::kTargetPosition, 0, 4);
  if (cw == nullptr || tp == nullptr || l.len > 8 || l.cob_id == 0 || l.cob_id > 0x7FF)
    return Result::kBadValue;
  CanFrame f;
  f.id = l.cob_id;
  f.len = l.len;
  put_u16(f.data + cw->offset, controlword);
  put_u32(f.data + tp->offset, static_cast<std::uint32_t>(target));
  out = f;
  return Result::kOk;
}

Result decode_csp_tpdo(const PdoLayout& l, const CanFrame& f, CspFeedback& out) noexcept {
  if (f.flags != 0) return Result::kNotCanopen;
  if (f.id != l.cob_id) return Result::kWrongId;
  if (f.len != l.len || f.len > 8) return Result::kBadLength;
  const PdoEntry* sw = find_entry(l, od::kStatusword, 0, 2);
  const PdoEntry* pa = find_entry(l, od::kPositionActual, 0, 4);
  if (sw == nullptr || pa == nullptr) return Result::kBadValue;
  out.node = static_cast<std::uint8_t>(f.id & 0x7F);
  out.statusword = get_u16(f.data + sw->offset);
  out.position_actual = static_cast<std::int32_t>(get_u32(f.data + pa->offset));
  return Result::kOk;
}

}  // namespace tissueq::firmware_if
