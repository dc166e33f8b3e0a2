#pragma once
// Drive personalities: how a firmware_if::Drive differs from today's `full`
// emulator, built from the facts of public EDS files and bug reports
// (docs/hal_can.md "Drive personalities and interop"). A personality is a name
// for a fixed set of traits; the Drive reads the traits when it builds its
// dictionary and when it applies the rules that differ. Pure, noexcept,
// allocation-free, real-time safe.
#include <cstdint>

namespace tissueq::firmware_if {

enum class Personality : std::uint8_t {
  kFull,             // today's emulator (the default): every object the master uses
  kMinimal,          // only CiA 301/402 mandatory objects (see traits_of)
  kFixedMapping,     // const PDO mapping + read-only COB-IDs; cycle in RPDO3/TPDO3
  kStrictRemap,      // Copley / CANopenNode remap discipline, refuses remap in operational
  kBootsInFault,     // statusword 0x0218 + EMCY at boot; fault reset = edge held >= 1 ms
  kNoCsp,            // 0x6502 without the CSP bit, 0x6060 = 8 refused
  kHeartbeatAtBoot,  // 0x1017 = 100 ms at power-on, 0x1018 without the serial number
  kWriteOnlyMode,    // 0x6060 write-only (SDO read aborts), no 0x60C2, 0x1018 sub 1 only
  kMsPeriod,         // 0x60C2:2 fixed at -3 (ms), 0x60C2:1 <= 100, 0x1006 checked at SYNC
  kCount
};

// What a personality changes. All false / defaults = `full`.
struct Traits {
  std::uint8_t identity_subs = 4;       // 0x1018:0 (1..4: highest sub-index present)
  bool consumer_heartbeat = true;       // 0x1016 present
  bool interpolation_period = true;     // 0x60C2 present
  bool ms_period = false;               // 0x60C2:2 read-only -3, :1 in 1..100; 0x1006 checked
  bool limits = true;                   // 0x6065, 0x606C, 0x607D, 0x6080, 0x60C5 present
  bool guarding = false;                // 0x100C / 0x100D present (0 = guarding off)
  bool event_timer = false;             // 0x1800..0x1803:5 present (sub 0 = 5)
  bool modes_object = false;            // 0x6502 present
  bool csp = true;                      // CSP bit in 0x6502, 0x6060 = 8 accepted
  bool mode_write_only = false;         // 0x6060 write-only
  bool fixed_mapping = false;           // mapping and COB-IDs read-only (402 defaults)
  bool strict_remap = false;            // 0x06010000 unless disabled + sub 0 = 0; not in op.
  bool boots_in_fault = false;          // fault at power-on, EMCY 0x5000; reset held >= 1 ms
  bool tpdo_no_rtr = false;             // TPDO COB-IDs with bit 30 (no RTR allowed)
  bool device_name = false;             // 0x1008 (longer than 4 bytes: segmented upload)
  std::uint16_t boot_heartbeat_ms = 0;  // != 0: 0x1017 at power-on whatever the config says
};

// The traits of `p` (kFull for an out-of-range value).
Traits traits_of(Personality p) noexcept;
// "full", "minimal", "fixed-mapping", "strict-remap", "boots-in-fault", "no-csp",
// "heartbeat-at-boot", "write-only-mode", "ms-period".
const char* to_string(Personality p) noexcept;
// The personality called `name` (the strings above); false when unknown.
bool parse_personality(const char* name, Personality& out) noexcept;

// The device name 0x1008 of the personalities that have one (> 4 bytes, so an
// SDO upload of it is segmented).
inline constexpr char kDeviceName[] = "tissueq-emu CiA402 servo";
// The EMCY a boots-in-fault drive sends after its boot-up (CiA 301 0x3220: DC
// link under-voltage, i.e. the power stage not ready).
inline constexpr std::uint16_t kBootFaultEmcy = 0x3220;
// 0x6502 bits (CiA 402): pp 0, pv 2, hm 5, ip 6, csp 7.
inline constexpr std::uint32_t kModesNoCsp = 0x65;
inline constexpr std::uint32_t kModesWithCsp = 0xE5;

}  // namespace tissueq::firmware_if
