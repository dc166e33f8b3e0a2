// The scan verdict's EDS side (verdict_text.hpp): with arm.axes[].eds, what
// the EDS-driven plan of `tissueq run` (eds_plan.hpp) decides from what the
// scan read: the PDO refusal when the file rules the re-mapping out, and the
// notes on where the file and the node disagree.
#include <cstdio>
#include <cstring>

#include "tissueq/hal_can/eds_plan.hpp"
#include "verdict_text.hpp"

namespace tissueq::hal_can::verdict {

namespace {
namespace fi = tissueq::firmware_if;

struct Obj {
  std::uint16_t index;
  std::uint8_t sub;
};
// The optional objects the plan reads only when the EDS declares them.
constexpr Obj kOptional[] = {{0x1018, 2}, {0x1018, 3}, {0x1018, 4}, {0x6502, 0},
                             {0x1016, 0}, {0x1016, 1}, {0x60C2, 1}, {0x60C2, 2}};

// Appends " 0xIIII:S" to a list buffer.
void add(char* list, std::size_t n, const Obj& o) {
  const std::size_t used = std::strlen(list);
  say(list + used, n - used, "%s0x%04X:%u", used == 0 ? "" : ", ", static_cast<unsigned>(o.index),
      static_cast<unsigned>(o.sub));
}

// The first write of the direction's re-mapping the EDS refuses, as its reason.
const char* remap_refusal(const AxisConfig& ax, bool rpdo, fi::WriteCheck& w) {
  fi::SdoStep steps[kRemapSteps];
  remap_group(ax.node, rpdo, 1, steps);
  for (const fi::SdoStep& st : steps) {
    w = fi::check_write(ax.eds.facts, st.index, st.sub, st.size);
    if (!w.allowed) return w.reason;
  }
  return "";
}

void pdo_set(std::uint8_t mask, bool rpdo, char* buf, std::size_t n) {
  const char* kind = rpdo ? "RPDO" : "TPDO";
  if (mask == 0x0F) {
    say(buf, n, "%s1..4", kind);
    return;
  }
  int k = 1;
  while (k < 4 && (mask & (1u << (k - 1))) == 0) ++k;
  say(buf, n, "%s%d (the one the EDS declares with them)", kind, k);
}

constexpr std::uint32_t kCycle[2][2] = {{0x60410010, 0x60640020}, {0x60400010, 0x607A0020}};
}  // namespace

bool refuse_by_eds_pdos(const NodeReport& r, const AxisConfig& ax, NodeVerdict& v) noexcept {
  if (!ax.eds.facts.loaded) return false;
  for (bool rpdo : {true, false}) {
    if (eds_plans_remap(ax, rpdo)) continue;
    const std::uint8_t mask = eds_read_back_mask(ax.eds, rpdo);
    if (carried_by(r, rpdo, kCycle[rpdo][0], kCycle[rpdo][1], mask) != 0) continue;
    fi::WriteCheck w;
    char set[64];
    pdo_set(mask, rpdo, set, sizeof set);
    say(v.reason, sizeof v.reason,
        "node %u: EDS %s rules out re-mapping %s1 (%s) and no %s carries %s now: the cycle "
        "needs them in one %s; change: the drive's PDO set (its tool or DCF), or "
        "arm.axes[].eds if the file is not this drive's",
        static_cast<unsigned>(r.node), ax.eds.file.data(), rpdo ? "RPDO" : "TPDO",
        remap_refusal(ax, rpdo, w), set, rpdo ? "6040+607A" : "6041+6064", rpdo ? "RPDO" : "TPDO");
    return true;
  }
  return false;
}

void add_eds_notes(const NodeReport& r, const AxisConfig& ax, NodeVerdict& v) noexcept {
  const fi::DriveFacts& f = ax.eds.facts;
  const char* file = ax.eds.file.data();
  char unused[128] = {}, missing[128] = {};
  for (const Obj& o : kOptional) {
    const ObjectRead* read = r.find(o.index, o.sub);
    const bool declared = f.get(o.index, o.sub).readable();
    if (ok(read) && !declared) add(unused, sizeof unused, o);
    if (read != nullptr && read->status == ReadStatus::kAborted && declared)
      add(missing, sizeof missing, o);
  }
  if (unused[0] != '\0')
    note(v, "answered on the bus but not in EDS %s (tissueq run leaves them unused): %s", file,
         unused);
  if (missing[0] != '\0')
    note(v, "declared in EDS %s but the node aborts reading them: %s (is the file this drive's?)",
         file, missing);
  for (const Obj& o : {Obj{0x1000, 0}, Obj{0x1018, 1}, Obj{0x1018, 2}, Obj{0x1018, 3}}) {
    const fi::ObjectFact& d = f.get(o.index, o.sub);
    std::uint32_t x = 0;
    if (d.has_value && !d.node_relative && r.value(o.index, o.sub, x) && x != d.value)
      note(v, "0x%04X:%u = 0x%08X on the node, 0x%08X in EDS %s (is the file this drive's?)",
           static_cast<unsigned>(o.index), static_cast<unsigned>(o.sub), x, d.value, file);
  }
  for (bool rpdo : {true, false}) {
    if (eds_plans_remap(ax, rpdo)) continue;
    const std::uint8_t mask = eds_read_back_mask(ax.eds, rpdo);
    const int n = carried_by(r, rpdo, kCycle[rpdo][0], kCycle[rpdo][1], mask);
    fi::WriteCheck w;
    if (n != 0)
      note(v, "EDS %s: %s1 not re-mapped (%s): %s%d used as the drive has it", file,
           rpdo ? "RPDO" : "TPDO", remap_refusal(ax, rpdo, w), rpdo ? "RPDO" : "TPDO", n);
  }
}

}  // namespace tissueq::hal_can::verdict
