#pragma once
// The commissioning verdict of `tissueq can scan --config F`: from what
// BusScanner read on the bus and what the run configuration asks for, node by
// node, whether `tissueq run` will start and, if not, exactly why in one
// line. Pure, noexcept, no allocation (fixed text buffers); real-time safe,
// though only tools call it.
//
// The rules (docs/hal_can.md "Commissioning: tissueq can scan"), those of
// CanMaster's start-up, first refusal wins: configured node not scanned or not
// found; 0x1000 unreadable or not CiA 402; the node stopped answering; 0x6502
// read without the CSP bit (bit 7); 0x1018:1 unreadable, or 0x1018:1..3
// unreadable or different where arm.axes[].expect sets them; no producer
// heartbeat 0x1017; no 0x60C2 unless arm.allow_sync_only; no 0x1016 when
// arm.require_drive_supervision; no readable RPDO / TPDO mapping object; a
// node on the bus with the master's heartbeat id. What the master tolerates
// (absent 0x1018:2..4, 0x6502, 0x1016 by default, 0x60C2 with
// allow_sync_only; 0x6060 write-only) is a note, not a refusal.
//
// With arm.axes[].eds the node is judged by the EDS-driven plan `tissueq run`
// follows (eds_plan.hpp, the same rules as CanMaster): the file's own refusal
// first (no CSP bit, a needed object absent or not writable: refused before
// any frame, whatever the bus says); then the bus refusals with only what the
// file declares (0x6502, 0x1018:2..3 for expect, 0x60C2 and 0x1016 used only
// when declared and writable); a re-mapping the file rules out needs a PDO of
// the read-back set that carries the cycle now. Notes add what the node
// answers but the file lacks (left unused) and the reverse, and identity
// values that differ from the file's.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/hal_can/axis_config.hpp"
#include "tissueq/hal_can/bus_scanner.hpp"

namespace tissueq::hal_can {

// What the scan is judged against: the run configuration's arm (nodes,
// heartbeat, master node, and arm.axes[].expect: identity values checked only
// where set, never by default).
struct ScanPlan {
  CanArmConfig arm{};
};

struct NodeVerdict {
  std::uint8_t node = 0;
  int axis = -1;            // arm.axes index, -1: on the bus but not configured
  bool will_start = false;  // configured and nothing refuses it
  char reason[512] = {};    // one line: why not ("" when it will start)
  char notes[1024] = {};    // "; "-separated observations that do not stop it
  char eds[160] = {};       // arm.axes[].eds the plan follows ("" without one)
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

}  // namespace tissueq::hal_can
