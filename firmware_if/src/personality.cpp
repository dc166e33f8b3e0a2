#include "tissueq/firmware_if/personality.hpp"

#include <cstring>

namespace tissueq::firmware_if {

namespace {
constexpr const char* kNames[] = {
    "full",   "minimal",           "fixed-mapping",   "strict-remap", "boots-in-fault",
    "no-csp", "heartbeat-at-boot", "write-only-mode", "ms-period"};
static_assert(sizeof kNames / sizeof kNames[0] == static_cast<std::size_t>(Personality::kCount));
}  // namespace

Traits traits_of(Personality p) noexcept {
  Traits t;
  switch (p) {
    case Personality::kMinimal:
      // CiA 301 mandatory: 0x1000, 0x1001, 0x1017 (no guarding), 0x1018:0..1;
      // the PDO objects of the PDOs it has; CiA 402 what CSP needs: 0x6040,
      // 0x6041, 0x6060, 0x6061, 0x6064, 0x607A. Everything else is optional.
      t.identity_subs = 1;
      t.consumer_heartbeat = false;
      t.interpolation_period = false;
      t.limits = false;
      break;
    case Personality::kFixedMapping:  // maxon EPOS4 / Wittenstein-like PDO set
      t.fixed_mapping = true;
      t.tpdo_no_rtr = true;
      break;
    case Personality::kStrictRemap:  // Technosoft iPOS-like: guarding, event timer
      t.strict_remap = true;
      t.guarding = true;
      t.event_timer = true;
      break;
    case Personality::kBootsInFault:
      t.boots_in_fault = true;
      t.modes_object = true;
      t.device_name = true;
      break;
    case Personality::kNoCsp:  // Technosoft: pp, pv, hm, ip, no CSP bit
      t.modes_object = true;
      t.csp = false;
      break;
    case Personality::kHeartbeatAtBoot:  // Roboteq-like: 100 ms at boot, no serial
      t.boot_heartbeat_ms = 100;
      t.identity_subs = 3;
      break;
    case Personality::kWriteOnlyMode:  // Technosoft IDM-like
      t.mode_write_only = true;
      t.interpolation_period = false;
      t.identity_subs = 1;
      break;
    case Personality::kMsPeriod:  // maxon EPOS4-like 0x60C2, sync timeout
      t.ms_period = true;
      t.tpdo_no_rtr = true;
      break;
    default:
      break;
  }
  return t;
}

const char* to_string(Personality p) noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < static_cast<std::size_t>(Personality::kCount) ? kNames[i] : "unknown";
}

bool parse_personality(const char* name, Personality& out) noexcept {
  if (name == nullptr) return false;
  for (std::size_t i = 0; i < static_cast<std::size_t>(Personality::kCount); ++i) {
    if (std::strcmp(name, kNames[i]) == 0) {
      out = static_cast<Personality>(i);
      return true;
    }
  }
  return false;
}

}  // namespace tissueq::firmware_if
