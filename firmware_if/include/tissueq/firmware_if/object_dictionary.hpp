#pragma once
// A fixed-capacity CANopen object dictionary: (index, sub-index) -> value of 8,
// 16 or 32 bits, with access rights and PDO mappability. Storage is a
// std::array sized at compile time; lookups are bounded linear scans (the table
// has < 200 entries). Pure, noexcept, no allocation, real-time safe.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tissueq::firmware_if {

enum class Access : std::uint8_t { kReadOnly, kReadWrite, kWriteOnly };
enum class Mappable : std::uint8_t { kNo, kRpdo, kTpdo };

struct OdEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;  // 8, 16 or 32
  Access access = Access::kReadOnly;
  Mappable mappable = Mappable::kNo;
  std::uint32_t value = 0;  // zero-extended raw bits (signed objects: two's complement)
};

class ObjectDictionary {
 public:
  static constexpr std::size_t kCapacity = 192;

  // Adds an entry; false when full or (index, sub) already exists. Set-up only.
  bool add(std::uint16_t index, std::uint8_t sub, std::uint8_t bits, Access access,
           std::uint32_t value, Mappable mappable = Mappable::kNo) noexcept;
  // The entry, or nullptr when (index, sub) does not exist.
  OdEntry* find(std::uint16_t index, std::uint8_t sub) noexcept;
  const OdEntry* find(std::uint16_t index, std::uint8_t sub) const noexcept;
  // True when any sub-index of `index` exists (tells 0x06020000 from 0x06090011).
  bool has_index(std::uint16_t index) const noexcept;
  // Raw value, 0 when missing (callers use entries they added themselves).
  std::uint32_t get(std::uint16_t index, std::uint8_t sub) const noexcept;
  // Sets the raw value regardless of access rights (the device's own updates);
  // false when missing.
  bool set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept;
  std::size_t size() const noexcept { return size_; }
  void clear() noexcept { size_ = 0; }

 private:
  std::array<OdEntry, kCapacity> entries_{};
  std::size_t size_ = 0;
};

}  // namespace tissueq::firmware_if
