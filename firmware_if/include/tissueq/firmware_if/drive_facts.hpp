#pragma once
// DriveFacts: a fixed-size digest of a drive's EDS/DCF (CiA 306) for the
// master: which of the objects the CSP start-up plan touches exist, how they
// may be accessed, and their declared values. Built outside the cycle by
// firmware_if_eds (make_drive_facts in eds.hpp); reading it needs no parser,
// no allocation and no exceptions, so hal_can can consult it while it plans.
//
// Every function here is pure, noexcept, allocation-free and real-time safe.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tissueq::firmware_if {

// CiA 306 AccessType (kAbsent: the EDS does not declare the entry).
enum class EdsAccess : std::uint8_t { kAbsent, kRo, kWo, kRw, kRwr, kRww, kConst };
const char* to_string(EdsAccess a) noexcept;

struct ObjectFact {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  EdsAccess access = EdsAccess::kAbsent;
  bool pdo_mappable = false;
  bool has_value = false;       // DefaultValue (or DCF ParameterValue) given and numeric
  bool node_relative = false;   // the value was "$NODEID+x" and no node id was known
  std::uint16_t data_type = 0;  // CiA 301 data type index (0x0007 = UNSIGNED32, ...)
  std::uint32_t value = 0;      // the declared value, low 32 bits (signed: two's complement)

  bool exists() const noexcept { return access != EdsAccess::kAbsent; }
  bool writable() const noexcept {
    return access == EdsAccess::kWo || access == EdsAccess::kRw || access == EdsAccess::kRwr ||
           access == EdsAccess::kRww;
  }
  bool readable() const noexcept { return exists() && access != EdsAccess::kWo; }
};

// The answer to "may the master write (index, sub)?": `reason` is one line
// naming the object, e.g. "0x1A02:1 is const in the EDS (fixed mapping)".
struct WriteCheck {
  bool allowed = false;
  char reason[96] = {};
};

// Whether the EDS says the drive supports cyclic synchronous position mode
// (0x6502 bit 7): kYes / kNo from its declared value, kUnknown when 0x6502 is
// absent or has no value (e.g. "read from device"): only the drive can tell.
enum class CspSupport : std::uint8_t { kUnknown, kYes, kNo };
const char* to_string(CspSupport c) noexcept;

struct DriveFacts {
  // The watched objects, in a fixed order: 0x1000, 0x1001, 0x1005, 0x1006,
  // 0x1008, 0x100C, 0x100D, 0x1016:0/1, 0x1017, 0x1018:0..4 (15); RPDO/TPDO
  // 1..4 communication subs 0, 1, 2, 3, 5 (40) and mapping subs 0..8 (72); the
  // CiA 402 objects 0x603F, 0x6040, 0x6041, 0x6060, 0x6061, 0x6064, 0x6065,
  // 0x607A, 0x607D:0..2, 0x6080, 0x60C2:0..2, 0x60C5, 0x6502 (17).
  static constexpr std::size_t kWatched = 15 + 40 + 72 + 17;
  std::array<ObjectFact, kWatched> objects{};

  bool loaded = false;  // built from a file (false: a default-constructed digest)
  // [DeviceInfo]
  std::uint32_t vendor_number = 0;
  std::uint32_t product_number = 0;
  std::uint32_t revision_number = 0;
  bool has_vendor_number = false, has_product_number = false, has_revision_number = false;
  std::uint8_t granularity = 0;  // 0: no mapping possible; 1..64 bits
  std::uint8_t nr_rxpdo = 0;
  std::uint8_t nr_txpdo = 0;
  bool simple_boot_up_slave = false;
  std::uint8_t node_id = 0;    // DCF [DeviceComissioning] NodeID (0: none)
  std::uint16_t warnings = 0;  // parser warnings (details in the Eds)

  // The fact for (index, sub): a watched object, or a static absent fact
  // (index 0) when (index, sub) is not in the watch list.
  const ObjectFact& get(std::uint16_t index, std::uint8_t sub) const noexcept;
  ObjectFact* find(std::uint16_t index, std::uint8_t sub) noexcept;
  bool watched(std::uint16_t index, std::uint8_t sub) const noexcept;

  // 0x6502 bit 7 (CSP) as declared.
  CspSupport csp() const noexcept;
  // true when every declared entry (sub 0 and 1..n) of the mapping object
  // 0x1600+n-1 (rpdo) / 0x1A00+n-1 is const or ro: the PDO cannot be re-mapped.
  // false when the object is absent or any entry is writable. n = 1..4.
  bool mapping_fixed(bool rpdo, int n) const noexcept;
  // The declared mapping of PDO n (sub 0 value and entries 1..count) into
  // `entries` (capacity 8). Returns the count, 0 when sub 0 has no value.
  std::size_t declared_mapping(bool rpdo, int n, std::uint32_t* entries) const noexcept;
  // Bit s (0..4) set when 0x1018:s is declared.
  std::uint8_t identity_subs() const noexcept;
};

// Fills `f.objects` with the watch list (index/sub set, every entry absent).
void init_watch_list(DriveFacts& f) noexcept;

// May the master write `size_bytes` (0: unknown) to (index, sub)? Allowed
// when the entry is declared rw/wo/rwr/rww. Refused, with the reason, when it
// is absent, ro or const, or the size does not match the data type. An object
// outside the watch list is refused with "not in the DriveFacts watch list"
// (the full model, Eds::check_write in eds.hpp, can answer for any object).
WriteCheck check_write(const DriveFacts& f, std::uint16_t index, std::uint8_t sub,
                       std::uint8_t size_bytes = 0) noexcept;
// The same rule on one fact (used by both checks).
WriteCheck check_write(const ObjectFact& o, std::uint16_t index, std::uint8_t sub,
                       std::uint8_t size_bytes) noexcept;

// Size in bytes of a CiA 301 basic data type (BOOLEAN 1, INTEGER8..64,
// UNSIGNED8..64, REAL32/64, the 24/40/48/56-bit types); 0 for strings,
// domains and unknown types.
std::uint8_t data_type_bytes(std::uint16_t data_type) noexcept;

}  // namespace tissueq::firmware_if
