#include "tissueq/firmware_if/object_dictionary.hpp"

namespace tissueq::firmware_if {

bool ObjectDictionary::add(std::uint16_t index, std::uint8_t sub, std::uint8_t bits, Access access,
                           std::uint32_t value, Mappable mappable) noexcept {
  if (size_ >= kCapacity || find(index, sub) != nullptr) return false;
  if (bits != 8 && bits != 16 && bits != 32) return false;
  const std::uint32_t mask = bits == 32 ? 0xFFFFFFFFu : ((1u << bits) - 1u);
  entries_[size_++] = OdEntry{index, sub, bits, access, mappable, value & mask};
  return true;
}

OdEntry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (entries_[i].index == index && entries_[i].sub == sub) return &entries_[i];
  }
  return nullptr;
}

const OdEntry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (entries_[i].index == index && entries_[i].sub == sub) return &entries_[i];
  }
  return nullptr;
}

bool ObjectDictionary::has_index(std::uint16_t index) const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (entries_[i].index == index) return true;
  }
  return false;
}

std::uint32_t ObjectDictionary::get(std::uint16_t index, std::uint8_t sub) const noexcept {
  const OdEntry* e = find(index, sub);
  return e != nullptr ? e->value : 0;
}

bool ObjectDictionary::set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept {
  OdEntry* e = find(index, sub);
  if (e == nullptr) return false;
  e->value = e->bits == 32 ? value : (value & ((1u << e->bits) - 1u));
  return true;
}

}  // namespace tissueq::firmware_if
