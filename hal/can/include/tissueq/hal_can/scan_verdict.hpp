#pragma once
// The commissioning verdict of `tissueq can scan --config F`: from what
// BusScanner read on the bus and what the run configuration asks for, node by
// node, whether `tissueq run` will start and, if not, exactly why in one
// line. Pure, noexcept, no allocation (fixed text buffers); real-time safe,
// though only tools call it.
//
// The rules (docs/hal_can.md "Commissioning: tissueq can scan"), first
// refusal wins: configured node not found; 0x1000 unreadable or not CiA 402;
// 0x6502 read without the CSP bit (bit 7); identity 0x1018:1..3 unreadable
// or different from an expectation the config sets; no producer heartbeat
// 0x1017; no readable RPDO / TPDO mapping object; a node on the bus with the
// master's heartbeat id. What the master tolerates (issue 14 item 1: absent
// 0x1018:2..4, 0x1016, 0x100C/D, 0x1800:5, 0x6502, 0x60C2; 0x6060 write-only)
// is a note, not a refusal.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/hal_can/bus_scanner.hpp"

namespace tissueq::hal_can {

// Identity values a configuration may require (arm.axes[].expect); a value
// is checked only when its flag is set (never by default).
struct IdentityExpectation {
  bool vendor = false, product = false, revision = false;
  std::uint32_t vendor_id = 0, product_code = 0, revision_number = 0;
};

struct ScanPlan {
  CanArmConfig arm{};                                    // nodes, heartbeat, master node
  std::array<IdentityExpectation, hal::kAxes> expect{};  // per arm.axes[i]
};

struct NodeVerdict {
  std::uint8_t node = 0;
  int axis = -1;            // arm.axes index, -1: on the bus but not configured
  bool will_start = false;  // configured and nothing refuses it
  char reason[240] = {};    // one line: why not ("" when it will start)
  char notes[1024] = {};    // "; "-separated observations that do not stop it
};

struct ScanVerdict {
  static constexpr std::size_t kMax = hal::kAxes + 127;
  std::array<NodeVerdict, kMax> nodes{};  // configured axes first, then unconfigured nodes
  std::size_t count = 0;
  bool will_start = false;  // every configured node will start
};

// The verdict for one configured axis (`report` nullptr: the node was not found).
NodeVerdict judge_axis(const NodeReport* report, std::size_t axis, const ScanPlan& plan,
                       std::uint32_t listen_ms) noexcept;
// Every configured axis, then every found node the config does not name.
void judge(const BusScanner& scan, const ScanPlan& plan, ScanVerdict& out) noexcept;

// CiA 301 table 22 text of an SDO abort code ("object does not exist in the
// object dictionary"); "unknown abort code" for others.
const char* abort_text(std::uint32_t code) noexcept;

}  // namespace tissueq::hal_can
