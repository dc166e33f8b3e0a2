// CanMaster start-up with a drive's EDS/DCF digest (AxisConfig::eds,
// arm.axes[].eds): the refusals the file allows before any frame (no CSP bit
// in 0x6502, a needed object absent or not writable), the SDO writes the plan
// may make (check_write), the PDO1 re-mapping groups and, for a PDO the EDS
// declares fixed, the declared PDO read back alone (docs/hal_can.md
// "EDS-driven start-up"). The rules themselves are eds_plan.hpp's (the scan
// verdict follows the same ones). Without an EDS every query answers as
// before: the plan is the one of can_master_startup.cpp, unchanged.
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"
#include "tissueq/hal_can/eds_plan.hpp"

namespace tissueq::hal_can {

bool CanMaster::eds_writes(std::size_t a, std::uint16_t index, std::uint8_t sub,
                           std::uint8_t size) const noexcept {
  return eds_plan_writes(cfg_.axes[a].eds, index, sub, size);
}

bool CanMaster::eds_reads(std::size_t a, std::uint16_t index, std::uint8_t sub) const noexcept {
  return eds_plan_reads(cfg_.axes[a].eds, index, sub);
}

// "start-up (eds): node N: <what> in EDS <file><after>; change: <change>" (no
// drive state: nothing was sent yet).
bool CanMaster::check_eds(std::size_t a) noexcept {
  char line[sizeof failure_ - 16];
  if (!eds_refusal(cfg_.axes[a], a, line, sizeof line)) return true;
  std::snprintf(failure_, sizeof failure_, "start-up (eds): %s", line);
  failure_reason_ = rt::Reason::kProtocol;
  phase_ = Phase::kFailed;
  return false;
}

// PDO1 re-mapping per CiA 301 (eds_plan.hpp remap_group; a refused write
// ends that PDO's group: its mapping is then used as the drive has it). With
// an EDS a group is planned only when the file declares each of its writes
// allowed (a const mapping, a read-only COB-ID: the PDO is used as declared,
// no write tried).
std::size_t CanMaster::plan_remap(std::size_t a, fi::SdoStep* p) noexcept {
  std::size_t n = 0;
  for (std::size_t d = 0; d < 2; ++d) {
    const bool rpdo = d == 0;
    remap_last_[a][d] = kNoStep;
    if (!eds_plans_remap(cfg_.axes[a], rpdo)) continue;
    fi::SdoStep steps[kRemapSteps];
    remap_group(cfg_.axes[a].node, rpdo, static_cast<std::uint8_t>(d + 1), steps);
    for (const fi::SdoStep& st : steps) p[n++] = st;
    remap_last_[a][d] = static_cast<std::uint8_t>(n - 1);
  }
  remap_steps_[a] = static_cast<std::uint8_t>(n);
  return n;
}

std::uint8_t CanMaster::read_back_mask(std::size_t a, bool rpdo) const noexcept {
  return eds_read_back_mask(cfg_.axes[a].eds, rpdo);
}

}  // namespace tissueq::hal_can
