// The EDS-driven start-up plan as pure queries (eds_plan.hpp): what
// CanMaster's start-up and the scan verdict both follow.
#include "tissueq/hal_can/eds_plan.hpp"

#include <cstdio>

#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"

namespace tissueq::hal_can {

namespace {
namespace fi = tissueq::firmware_if;
namespace od = fi::od;

// The objects start-up cannot do without, and what a deployer changes when
// the EDS rules one out.
struct Needed {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint8_t write_size;  // 0: read
  const char* name;
  const char* change;
};
constexpr Needed kNeeded[] = {
    {od::kDeviceType, 0, 0, "device type",
     "a CiA 402 drive on this node (0x1000 is mandatory in CiA 301)"},
    {od::kIdentity, 1, 0, "identity: vendor id",
     "a drive with the CiA 301 mandatory identity 0x1018:1"},
    {od::kProducerHeartbeat, 0, 2, "producer heartbeat time",
     "a drive whose 0x1017 is writable (tissueq supervises each drive by its heartbeat)"},
    {od::kModesOfOperation, 0, 1, "modes of operation",
     "a drive whose 0x6060 is writable (tissueq sets mode 8, CSP)"},
    {od::kModesDisplay, 0, 0, "modes of operation display",
     "a drive with a readable 0x6061 (the mode is read back)"},
};

const char* access_text(const fi::ObjectFact& o) noexcept {
  return !o.exists()                         ? "is not"
         : o.access == fi::EdsAccess::kConst ? "is const"
         : o.access == fi::EdsAccess::kRo    ? "is read-only (ro)"
         : o.access == fi::EdsAccess::kWo    ? "is write-only (wo)"
                                             : "has another size";
}

void say(const AxisConfig& ax, const char* what, const char* after, const char* change, char* out,
         std::size_t n) noexcept {
  std::snprintf(out, n, "node %u: %s in EDS %s%s; change: %s", static_cast<unsigned>(ax.node), what,
                ax.eds.file.data(), after, change);
}
}  // namespace

bool eds_plan_writes(const AxisEds& e, std::uint16_t index, std::uint8_t sub,
                     std::uint8_t size) noexcept {
  return !e.facts.loaded || fi::check_write(e.facts, index, sub, size).allowed;
}

bool eds_plan_reads(const AxisEds& e, std::uint16_t index, std::uint8_t sub) noexcept {
  return !e.facts.loaded || e.facts.get(index, sub).readable();
}

bool eds_refusal(const AxisConfig& ax, std::size_t axis, char* out, std::size_t n) noexcept {
  if (n != 0) out[0] = '\0';
  const fi::DriveFacts& f = ax.eds.facts;
  if (!f.loaded) return false;
  char what[200];
  char change[200];
  if (f.csp() == fi::CspSupport::kNo) {
    std::snprintf(what, sizeof what, "0x6502 has no CSP bit (modes 0x%08X)",
                  static_cast<unsigned>(f.get(od::kSupportedModes, 0).value));
    std::snprintf(change, sizeof change, "a drive or firmware with CSP for arm.axes[%zu]", axis);
    say(ax, what, ": this drive cannot run tissueq (needs mode 8, cyclic synchronous position)",
        change, out, n);
    return true;
  }
  for (const Needed& k : kNeeded) {
    const fi::ObjectFact& o = f.get(k.index, k.sub);
    const fi::WriteCheck w = fi::check_write(f, k.index, k.sub, k.write_size);
    if (k.write_size != 0 ? w.allowed : o.readable()) continue;
    std::snprintf(what, sizeof what, "0x%04X:%u (%s) %s", static_cast<unsigned>(k.index),
                  static_cast<unsigned>(k.sub), k.name, access_text(o));
    char after[160];
    std::snprintf(after, sizeof after, ": tissueq %s it at start-up%s%s%s",
                  k.write_size != 0 ? "writes" : "reads", o.writable() ? " (" : "",
                  o.writable() ? w.reason : "", o.writable() ? ")" : "");
    std::snprintf(change, sizeof change, "%s, or arm.axes[%zu].eds if the file is not this drive's",
                  k.change, axis);
    say(ax, what, after, change, out, n);
    return true;
  }
  return false;
}

void remap_group(std::uint8_t node, bool rpdo, std::uint8_t group,
                 fi::SdoStep (&out)[kRemapSteps]) noexcept {
  const std::uint16_t comm = rpdo ? od::kRpdoComm : od::kTpdoComm;
  const std::uint16_t map = rpdo ? od::kRpdoMapping : od::kTpdoMapping;
  // TPDO1 with bit 30 (no RTR): never requested by RTR here, and drives
  // without RTR support (EPOS4: 0x40000180 + n) refuse an id without it.
  const std::uint32_t cob =
      rpdo ? fi::cob::kRpdo1 + node : od::kPdoNoRtr | (fi::cob::kTpdo1 + node);
  const std::uint32_t e1 =
      rpdo ? od::map_entry(od::kControlword, 0, 16) : od::map_entry(od::kStatusword, 0, 16);
  const std::uint32_t e2 =
      rpdo ? od::map_entry(od::kTargetPosition, 0, 32) : od::map_entry(od::kPositionActual, 0, 32);
  const auto wr = [group](std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v) {
    return fi::SdoStep{true, i, s, size, v, 0, 0, fi::step_flag::kRefusalOk, group};
  };
  out[0] = wr(comm, 1, 4, od::kPdoInvalid | cob);  // disable
  out[1] = wr(map, 0, 1, 0);                       // mapping off
  out[2] = wr(map, 1, 4, e1);
  out[3] = wr(map, 2, 4, e2);
  out[4] = wr(map, 0, 1, 2);     // mapping on, 2 entries
  out[5] = wr(comm, 2, 1, 1);    // transmission type 1: every SYNC
  out[6] = wr(comm, 1, 4, cob);  // enable
}

bool eds_plans_remap(const AxisConfig& ax, bool rpdo) noexcept {
  fi::SdoStep steps[kRemapSteps];
  remap_group(ax.node, rpdo, 1, steps);
  for (const fi::SdoStep& st : steps)
    if (!eds_plan_writes(ax.eds, st.index, st.sub, st.size)) return false;
  return true;
}

std::uint8_t eds_read_back_mask(const AxisEds& e, bool rpdo) noexcept {
  const fi::DriveFacts& f = e.facts;
  if (!f.loaded) return 0x0F;
  // Valid PDOs first, as the choice after the read-back (pick()).
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 1; k <= 4; ++k) {
      const auto comm = static_cast<std::uint16_t>((rpdo ? od::kRpdoComm : od::kTpdoComm) + k - 1);
      const fi::ObjectFact& cob = f.get(comm, 1);
      if (!cob.has_value || cob.node_relative) continue;
      if (pass == 0 && (cob.value & od::kPdoInvalid) != 0) continue;
      std::uint32_t entries[8] = {};
      const std::size_t count = f.declared_mapping(rpdo, k, entries);
      fi::PdoLayout l;
      if (count == 0 ||
          fi::layout_from_mapping(cob.value, entries, static_cast<std::uint8_t>(count), l) !=
              fi::Result::kOk)
        continue;
      if (rpdo ? fi::carries_csp_command(l) : fi::carries_csp_feedback(l))
        return static_cast<std::uint8_t>(1u << (k - 1));
    }
  }
  return 0x0F;
}

}  // namespace tissueq::hal_can
