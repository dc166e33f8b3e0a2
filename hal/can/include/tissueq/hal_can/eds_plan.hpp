#pragma once
// The EDS-driven start-up plan (arm.axes[].eds, docs/hal_can.md "EDS-driven
// start-up") as pure queries on one axis' configuration, shared by
// CanMaster's start-up (can_master_eds.cpp) and the commissioning verdict of
// `tissueq can scan --config` (scan_verdict.cpp): the scan judges a node by the
// very plan `tissueq run` follows. Without an EDS (facts not loaded) every
// query answers as the plan without one: everything may be read and written,
// no refusal, every PDO read back.
//
// Pure, noexcept, allocation-free, real-time safe (start-up only in practice).
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/master.hpp"  // SdoStep
#include "tissueq/hal_can/axis_config.hpp"

namespace tissueq::hal_can {

// true without an EDS, else when the EDS declares (index, sub) writable with
// that size (firmware_if::check_write) / readable.
bool eds_plan_writes(const AxisEds& e, std::uint16_t index, std::uint8_t sub,
                     std::uint8_t size) noexcept;
bool eds_plan_reads(const AxisEds& e, std::uint16_t index, std::uint8_t sub) noexcept;

// The refusal the EDS alone gives, before any frame: no CSP bit in 0x6502, or
// an object start-up cannot do without absent / not writable. true and one
// line in `out` ("node N: <what> in EDS <file>: <why>; change: <what to
// change>"), false (out = "") when the file rules nothing out or there is none.
bool eds_refusal(const AxisConfig& ax, std::size_t axis, char* out, std::size_t n) noexcept;

// The PDO1 re-mapping group of one direction (CiA 301: disable, sub 0 = 0,
// entries, sub 0 = 2, transmission type 1, enable) for `node`, into `out`.
inline constexpr std::size_t kRemapSteps = 7;
void remap_group(std::uint8_t node, bool rpdo, std::uint8_t group,
                 firmware_if::SdoStep (&out)[kRemapSteps]) noexcept;
// Whether the plan tries that re-mapping: every write of the group allowed by
// the EDS (always without one; a const mapping or a read-only COB-ID: no).
bool eds_plans_remap(const AxisConfig& ax, bool rpdo) noexcept;

// The PDOs (bit k-1 for PDO k) whose mapping start-up reads back when PDO1
// was not re-mapped: the one the EDS declares with the cycle's objects (valid
// ones first), else all four (0x0F).
std::uint8_t eds_read_back_mask(const AxisEds& e, bool rpdo) noexcept;

}  // namespace tissueq::hal_can
