// CanMaster start-up with a drive's EDS/DCF digest (AxisConfig::eds,
// arm.axes[].eds): the refusals the file allows before any frame (no CSP bit
// in 0x6502, a needed object absent or not writable), the SDO writes the plan
// may make (check_write), the PDO1 re-mapping groups and, for a PDO the EDS
// declares fixed, the declared PDO read back alone (docs/hal_can.md
// "EDS-driven start-up"). Without an EDS every query answers as before:
// the plan is the one of can_master_startup.cpp, unchanged.
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
namespace od = fi::od;
constexpr std::uint8_t kRefOk = fi::step_flag::kRefusalOk;

fi::SdoStep wr(std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v,
               std::uint8_t group) noexcept {
  return fi::SdoStep{true, i, s, size, v, 0, 0, kRefOk, group};
}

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
}  // namespace

bool CanMaster::eds_writes(std::size_t a, std::uint16_t index, std::uint8_t sub,
                           std::uint8_t size) const noexcept {
  const fi::DriveFacts& f = cfg_.axes[a].eds.facts;
  return !f.loaded || fi::check_write(f, index, sub, size).allowed;
}

bool CanMaster::eds_reads(std::size_t a, std::uint16_t index, std::uint8_t sub) const noexcept {
  const fi::DriveFacts& f = cfg_.axes[a].eds.facts;
  return !f.loaded || f.get(index, sub).readable();
}

// "start-up (eds): node N: <what> in EDS <file><after>; change: <change>" (no
// drive state: nothing was sent yet).
void CanMaster::fail_eds(std::size_t a, const char* what, const char* after,
                         const char* change) noexcept {
  std::snprintf(failure_, sizeof failure_, "start-up (eds): node %u: %s in EDS %s%s; change: %s",
                static_cast<unsigned>(cfg_.axes[a].node), what, cfg_.axes[a].eds.file.data(), after,
                change);
  failure_reason_ = rt::Reason::kProtocol;
  phase_ = Phase::kFailed;
}

bool CanMaster::check_eds(std::size_t a) noexcept {
  const fi::DriveFacts& f = cfg_.axes[a].eds.facts;
  if (!f.loaded) return true;
  char what[200];
  char change[200];
  if (f.csp() == fi::CspSupport::kNo) {
    std::snprintf(what, sizeof what, "0x6502 has no CSP bit (modes 0x%08X)",
                  static_cast<unsigned>(f.get(od::kSupportedModes, 0).value));
    std::snprintf(change, sizeof change, "a drive or firmware with CSP for arm.axes[%zu]", a);
    fail_eds(a, what, ": this drive cannot run tissueq (needs mode 8, cyclic synchronous position)",
             change);
    return false;
  }
  for (const Needed& n : kNeeded) {
    const fi::ObjectFact& o = f.get(n.index, n.sub);
    const fi::WriteCheck w = fi::check_write(f, n.index, n.sub, n.write_size);
    if (n.write_size != 0 ? w.allowed : o.readable()) continue;
    const char* is = !o.exists()                         ? "is not"
                     : o.access == fi::EdsAccess::kConst ? "is const"
                     : o.access == fi::EdsAccess::kRo    ? "is read-only (ro)"
                     : o.access == fi::EdsAccess::kWo    ? "is write-only (wo)"
                                                         : "has another size";
    std::snprintf(what, sizeof what, "0x%04X:%u (%s) %s", static_cast<unsigned>(n.index),
                  static_cast<unsigned>(n.sub), n.name, is);
    char after[160];
    std::snprintf(after, sizeof after, ": tissueq %s it at start-up%s%s%s",
                  n.write_size != 0 ? "writes" : "reads", o.writable() ? " (" : "",
                  o.writable() ? w.reason : "", o.writable() ? ")" : "");
    std::snprintf(change, sizeof change, "%s, or arm.axes[%zu].eds if the file is not this drive's",
                  n.change, a);
    fail_eds(a, what, after, change);
    return false;
  }
  return true;
}

// PDO1 re-mapping per CiA 301 (disable, sub 0 = 0, entries, sub 0 = 2, type
// 1, enable; a refused write ends that PDO's group: its mapping is then used
// as the drive has it). With an EDS a group is planned only when the file
// declares each of its writes allowed (a const mapping, a read-only COB-ID:
// the PDO is used as declared, no write tried).
std::size_t CanMaster::plan_remap(std::size_t a, fi::SdoStep* p) noexcept {
  const std::uint8_t node = cfg_.axes[a].node;
  struct PdoPlan {
    std::uint16_t comm, map;
    std::uint32_t cob, e1, e2;
  };
  const PdoPlan pdos[2] = {
      {od::kRpdoComm, od::kRpdoMapping, fi::cob::kRpdo1 + node,
       od::map_entry(od::kControlword, 0, 16), od::map_entry(od::kTargetPosition, 0, 32)},
      // TPDO1 with bit 30 (no RTR): never requested by RTR here, and drives
      // without RTR support (EPOS4: 0x40000180 + n) refuse an id without it.
      {od::kTpdoComm, od::kTpdoMapping, od::kPdoNoRtr | (fi::cob::kTpdo1 + node),
       od::map_entry(od::kStatusword, 0, 16), od::map_entry(od::kPositionActual, 0, 32)}};
  std::size_t n = 0;
  std::uint8_t group = 1;
  for (std::size_t d = 0; d < 2; ++d, ++group) {
    const PdoPlan& q = pdos[d];
    const fi::SdoStep steps[7] = {
        wr(q.comm, 1, 4, od::kPdoInvalid | q.cob, group),  // disable
        wr(q.map, 0, 1, 0, group),                         // mapping off
        wr(q.map, 1, 4, q.e1, group),
        wr(q.map, 2, 4, q.e2, group),
        wr(q.map, 0, 1, 2, group),      // mapping on, 2 entries
        wr(q.comm, 2, 1, 1, group),     // transmission type 1: every SYNC
        wr(q.comm, 1, 4, q.cob, group)  // enable
    };
    bool allowed = true;
    for (const fi::SdoStep& st : steps)
      allowed = allowed && eds_writes(a, st.index, st.sub, st.size);
    remap_last_[a][d] = kNoStep;
    if (!allowed) continue;
    for (const fi::SdoStep& st : steps) p[n++] = st;
    remap_last_[a][d] = static_cast<std::uint8_t>(n - 1);
  }
  remap_steps_[a] = static_cast<std::uint8_t>(n);
  return n;
}

std::uint8_t CanMaster::read_back_mask(std::size_t a, bool rpdo) const noexcept {
  const fi::DriveFacts& f = cfg_.axes[a].eds.facts;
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
