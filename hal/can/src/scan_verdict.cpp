#include "tissueq/hal_can/scan_verdict.hpp"

#include <cstdio>
#include <cstring>

#include "tissueq/hal_can/eds_plan.hpp"
#include "verdict_text.hpp"

namespace tissueq::hal_can {

namespace {

using verdict::carried_by;
using verdict::describe;
using verdict::note;
using verdict::ok;
using verdict::say;
namespace fi = tissueq::firmware_if;

constexpr const char* kIdentityName[] = {"", "vendor-ID", "product code", "revision number"};
constexpr const char* kExpectField[] = {"", "vendor_id", "product_code", "revision"};

bool any_mapping(const NodeReport& r, bool rpdo) {
  for (int n = 0; n < 4; ++n)
    if (ok(r.find(static_cast<std::uint16_t>((rpdo ? 0x1600 : 0x1A00) + n), 0))) return true;
  return false;
}

// 0x1000 unreadable or not CiA 402; the node stopped answering.
bool refuse_device(const NodeReport& r, NodeVerdict& v) {
  char why[160];
  const unsigned node = r.node;
  const ObjectRead* dt = r.find(0x1000, 0);
  if (!ok(dt)) {
    describe(dt, why, sizeof why);
    say(v.reason, sizeof v.reason, "node %u: 0x1000 device type unreadable (%s)", node, why);
    return true;
  }
  if ((dt->value & 0xFFFF) != 0x0192) {
    say(v.reason, sizeof v.reason,
        "node %u: 0x1000 device type 0x%08X is profile %u, not CiA 402 (0x0192): tissueq run "
        "drives CiA 402 servo drives only",
        node, dt->value, dt->value & 0xFFFF);
    return true;
  }
  if (r.gave_up) {
    std::size_t first = r.read_count;  // the first of the timeouts in a row
    while (first > 0 && r.reads[first - 1].status == ReadStatus::kTimedOut) --first;
    say(v.reason, sizeof v.reason,
        "node %u: stopped answering SDOs at 0x%04X:%u (no answer to %zu reads in a row after %zu "
        "answered): check the node and the bus",
        node, r.reads[first].index, r.reads[first].sub, r.read_count - first, first);
    return true;
  }
  return false;
}

// 0x6502 read without the CSP bit (with an EDS only when it declares 0x6502:
// the plan reads nothing else); 0x1018:1..3 against arm.axes[].expect.
bool refuse_modes_identity(const NodeReport& r, std::size_t axis, const ScanPlan& plan,
                           NodeVerdict& v) {
  char why[160];
  const unsigned node = r.node;
  const AxisConfig& ax = plan.arm.axes[axis];
  const ObjectRead* modes = r.find(0x6502, 0);
  if (eds_plan_reads(ax.eds, 0x6502, 0) && ok(modes) && (modes->value & 0x80u) == 0) {
    say(v.reason, sizeof v.reason,
        "node %u: 0x6502 has no CSP bit (modes 0x%08X): this drive cannot run tissueq (needs "
        "mode 8, cyclic synchronous position)",
        node, modes->value);
    return true;
  }
  const IdentityExpect& ex = ax.expect;
  const bool want[4] = {false, ex.vendor_id.has_value(), ex.product_code.has_value(),
                        ex.revision.has_value()};
  const std::uint32_t expected[4] = {0, ex.vendor_id.value_or(0), ex.product_code.value_or(0),
                                     ex.revision.value_or(0)};
  for (std::uint8_t s = 1; s <= 3; ++s) {
    const ObjectRead* id = r.find(0x1018, s);
    if (want[s] && !eds_plan_reads(ax.eds, 0x1018, s)) {
      say(v.reason, sizeof v.reason,
          "node %u: 0x1018:%u %s is not in EDS %s but arm.axes[%zu].expect.%s is set (tissueq "
          "run reads only what the EDS declares)",
          node, s, kIdentityName[s], ax.eds.file.data(), axis, kExpectField[s]);
      return true;
    }
    if (!ok(id) && (want[s] || s == 1)) {
      describe(id, why, sizeof why);
      if (want[s])
        say(v.reason, sizeof v.reason,
            "node %u: 0x1018:%u %s unreadable (%s) but arm.axes[%zu].expect.%s is set", node, s,
            kIdentityName[s], why, axis, kExpectField[s]);
      else
        say(v.reason, sizeof v.reason,
            "node %u: 0x1018:1 vendor-ID unreadable (%s): CiA 301 makes it mandatory", node, why);
      return true;
    }
    if (want[s] && id->value != expected[s]) {
      say(v.reason, sizeof v.reason,
          "node %u: 0x1018:%u %s 0x%08X differs from arm.axes[%zu].expect.%s 0x%08X", node, s,
          kIdentityName[s], id->value, axis, kExpectField[s], expected[s]);
      return true;
    }
  }
  return false;
}

// Whether the plan uses an optional object: the node answered `read` and,
// with an EDS, the file declares it readable and (index, sub) writable with
// `size` bytes. Else why not, in `why`.
bool plan_uses(const NodeReport& r, const AxisEds& e, std::uint16_t read, std::uint8_t read_sub,
               std::uint16_t index, std::uint8_t sub, std::uint8_t size, char* why, std::size_t n) {
  const ObjectRead* o = r.find(read, read_sub);
  if (!ok(o)) {
    describe(o, why, n);
    return false;
  }
  if (eds_plan_reads(e, read, read_sub) && eds_plan_writes(e, index, sub, size)) return true;
  const fi::ObjectFact& rf = e.facts.get(read, read_sub);
  if (!rf.readable()) {
    say(why, n, "answers on the bus, but EDS %s: 0x%04X:%u is %s in the EDS", e.file.data(),
        static_cast<unsigned>(read), static_cast<unsigned>(read_sub),
        rf.exists() ? "write-only (wo)" : "not");
    return false;
  }
  say(why, n, "answers on the bus, but EDS %s: %s", e.file.data(),
      fi::check_write(e.facts, index, sub, size).reason);
  return false;
}

// No producer heartbeat; no 0x60C2 unless allow_sync_only; no 0x1016 when
// require_drive_supervision (0x60C2 and 0x1016 as the plan takes them).
bool refuse_services(const NodeReport& r, std::size_t axis, const ScanPlan& plan, NodeVerdict& v) {
  char why[200];
  const unsigned node = r.node;
  const AxisEds& e = plan.arm.axes[axis].eds;
  const ObjectRead* hb = r.find(0x1017, 0);
  if (!ok(hb)) {
    describe(hb, why, sizeof why);
    say(v.reason, sizeof v.reason,
        "node %u: 0x1017 producer heartbeat unreadable (%s): tissueq run supervises each drive "
        "by its heartbeat (arm.heartbeat_ms %u)",
        node, why, static_cast<unsigned>(plan.arm.heartbeat_ms));
    return true;
  }
  if (!plan.arm.allow_sync_only && !plan_uses(r, e, 0x60C2, 2, 0x60C2, 1, 1, why, sizeof why)) {
    say(v.reason, sizeof v.reason,
        "node %u: no 0x60C2 interpolation time period (0x60C2:2 %s): set arm.allow_sync_only: "
        "true (the drive then interpolates over the SYNC period) or use a drive with 0x60C2",
        node, why);
    return true;
  }
  if (plan.arm.require_drive_supervision &&
      !plan_uses(r, e, 0x1016, 0, 0x1016, 1, 4, why, sizeof why)) {
    say(v.reason, sizeof v.reason,
        "node %u: no 0x1016 consumer heartbeat (%s) and arm.require_drive_supervision is true: "
        "set it false (the drive then runs unsupervised) or use a drive with 0x1016",
        node, why);
    return true;
  }
  return false;
}

// No readable RPDO / TPDO mapping object; with an EDS that rules out the
// re-mapping, no PDO of the read-back set carrying the cycle.
bool refuse_mapping(const NodeReport& r, const AxisConfig& ax, NodeVerdict& v) {
  char why[160];
  for (bool rpdo : {true, false}) {
    if (any_mapping(r, rpdo)) continue;
    describe(r.find(rpdo ? 0x1600 : 0x1A00, 0), why, sizeof why);
    say(v.reason, sizeof v.reason,
        "node %u: no %s mapping object 0x%04X..0x%04X readable (0x%04X:0 %s): the cycle needs %s",
        static_cast<unsigned>(r.node), rpdo ? "RPDO" : "TPDO", rpdo ? 0x1600 : 0x1A00,
        rpdo ? 0x1603 : 0x1A03, rpdo ? 0x1600 : 0x1A00, why,
        rpdo ? "controlword + target position in an RPDO" : "statusword + position in a TPDO");
    return true;
  }
  return verdict::refuse_by_eds_pdos(r, ax, v);
}

// The refusals, in CanMaster's start-up order; true when `v.reason` was set.
bool refuse(const NodeReport& r, std::size_t axis, const ScanPlan& plan, NodeVerdict& v) {
  return refuse_device(r, v) || refuse_modes_identity(r, axis, plan, v) ||
         refuse_services(r, axis, plan, v) || refuse_mapping(r, plan.arm.axes[axis], v);
}

// Observations that do not stop `tissueq run` (what the master tolerates).
void add_notes(const NodeReport& r, std::size_t axis, const ScanPlan& plan, NodeVerdict& v) {
  char why[200];
  const AxisConfig& ax = plan.arm.axes[axis];
  std::uint32_t x = 0;
  if (r.gave_up) return;  // the reason says it; the unread objects say nothing
  char subs[16] = {};
  const ObjectRead* first = nullptr;
  for (std::uint8_t s = 2; s <= 4; ++s) {
    const ObjectRead* id = r.find(0x1018, s);
    if (ok(id)) continue;
    if (first == nullptr) first = id;
    const std::size_t used = std::strlen(subs);
    say(subs + used, sizeof subs - used, used == 0 ? "%u" : ", %u", static_cast<unsigned>(s));
  }
  if (first != nullptr) {
    describe(first, why, sizeof why);
    note(v, "0x1018 sub %s absent (%s), optional in CiA 301", subs, why);
  }
  const ObjectRead* modes = r.find(0x6502, 0);
  if (!ok(modes)) {
    describe(modes, why, sizeof why);
    note(v, "no 0x6502 (%s): CSP support shows only when 0x6060 = 8 is written", why);
  }
  const ObjectRead* mode = r.find(0x6060, 0);
  if (mode != nullptr && mode->status == ReadStatus::kAborted && mode->abort_code == 0x06010001)
    note(v, "0x6060 is write-only (read aborts 0x06010001)");
  if (r.value(0x1017, 0, x) && x != plan.arm.heartbeat_ms)
    note(v, "0x1017 = %u ms now (tissueq run writes %u ms)", x,
         static_cast<unsigned>(plan.arm.heartbeat_ms));
  if (plan.arm.master_heartbeat_ms != 0 &&
      !plan_uses(r, ax.eds, 0x1016, 1, 0x1016, 1, 4, why, sizeof why)) {
    note(v,
         "no 0x1016:1 consumer heartbeat (%s): the drive will not stop by itself if the "
         "controller dies",
         why);
  }
  if (!plan_uses(r, ax.eds, 0x60C2, 1, 0x60C2, 1, 1, why, sizeof why) ||
      !plan_uses(r, ax.eds, 0x60C2, 2, 0x60C2, 1, 1, why, sizeof why)) {
    note(v,
         "no 0x60C2 interpolation period (%s): the drive follows the SYNCs only "
         "(arm.allow_sync_only)",
         why);
  }
  const int rx = carried_by(r, true, 0x60400010, 0x607A0020);
  const int tx = carried_by(r, false, 0x60410010, 0x60640020);
  if (rx != 0) note(v, "RPDO%d carries 6040+607A now", rx);
  if (tx != 0) note(v, "TPDO%d carries 6041+6064 now", tx);
  if (r.value(0x6041, 0, x) && (x & 0x4F) == 0x08)
    note(v, "statusword 0x%04X: in fault now (start-up sends one fault reset)", x);
  if (r.emcies != 0) note(v, "%u EMCY seen, last 0x%04X", r.emcies, r.last_emcy);
  if (r.last_state == fi::NmtState::kOperational) note(v, "operational now (another master?)");
  if (ax.eds.facts.loaded) verdict::add_eds_notes(r, ax, v);
}

// With an EDS: its refusal (the one CanMaster gives before any frame) wins.
bool refused_by_eds(const ScanPlan& plan, std::size_t axis, NodeVerdict& v) {
  const AxisEds& e = plan.arm.axes[axis].eds;
  if (!e.facts.loaded) return false;
  std::memcpy(v.eds, e.file.data(), sizeof v.eds < e.file.size() ? sizeof v.eds : e.file.size());
  v.eds[sizeof v.eds - 1] = '\0';
  return eds_refusal(plan.arm.axes[axis], axis, v.reason, sizeof v.reason);
}

}  // namespace

int verdict::carried_by(const NodeReport& r, bool rpdo, std::uint32_t a, std::uint32_t b,
                        std::uint8_t mask) noexcept {
  for (int n = 1; n <= 4; ++n) {
    if ((mask & (1u << (n - 1))) == 0) continue;
    const auto idx = static_cast<std::uint16_t>((rpdo ? 0x1600 : 0x1A00) + n - 1);
    std::uint32_t count = 0;
    if (!r.value(idx, 0, count)) continue;
    bool has_a = false, has_b = false;
    for (std::uint8_t s = 1; s <= count && s <= 8; ++s) {
      std::uint32_t e = 0;
      if (!r.value(idx, s, e)) continue;
      has_a = has_a || e == a;
      has_b = has_b || e == b;
    }
    if (has_a && has_b) return n;
  }
  return 0;
}

NodeVerdict judge_axis(const NodeReport* r, std::size_t axis, const ScanPlan& plan,
                       std::uint32_t listen_ms) noexcept {
  NodeVerdict v;
  v.axis = static_cast<int>(axis);
  v.node = plan.arm.axes[axis].node;
  if (refused_by_eds(plan, axis, v)) {
    if (r != nullptr) add_notes(*r, axis, plan, v);
    return v;
  }
  if (r == nullptr) {
    say(v.reason, sizeof v.reason,
        "node %u (arm.axes[%zu]): not found on the bus (no boot-up or heartbeat in %u ms, no "
        "answer to an SDO read of 0x1000)",
        static_cast<unsigned>(v.node), axis, listen_ms);
    return v;
  }
  if (!refuse(*r, axis, plan, v)) v.will_start = true;
  add_notes(*r, axis, plan, v);
  return v;
}

void judge(const BusScanner& scan, const ScanPlan& plan, ScanVerdict& out) noexcept {
  out.count = 0;
  out.will_start = true;
  const std::uint32_t listen_ms = scan.options().listen_us / 1000;
  for (std::size_t a = 0; a < plan.arm.axes.size(); ++a) {
    const std::uint8_t node = plan.arm.axes[a].node;
    if (node == 0 || node > 127 || !scan.options().nodes[node]) {
      NodeVerdict& v = out.nodes[out.count++];
      v = NodeVerdict{};
      v.node = node;
      v.axis = static_cast<int>(a);
      if (!refused_by_eds(plan, a, v))
        say(v.reason, sizeof v.reason, "node %u (arm.axes[%zu]): not scanned (outside --nodes)",
            static_cast<unsigned>(node), a);
      out.will_start = false;
      continue;
    }
    out.nodes[out.count] = judge_axis(scan.node(node), a, plan, listen_ms);
    out.will_start = out.will_start && out.nodes[out.count].will_start;
    ++out.count;
  }
  for (std::size_t i = 0; i < scan.found() && out.count < out.nodes.size(); ++i) {
    const NodeReport& r = scan.report(i);
    bool configured = false;
    for (const AxisConfig& a : plan.arm.axes) configured = configured || a.node == r.node;
    if (configured) continue;
    NodeVerdict& v = out.nodes[out.count++];
    v = NodeVerdict{};
    v.node = r.node;
    if (plan.arm.master_heartbeat_ms != 0 && r.node == plan.arm.master_node) {
      say(v.reason, sizeof v.reason,
          "node %u: on the bus with the id of tissueq's master heartbeat (0x%03X, "
          "arm.master_node): set arm.master_node to a free node id",
          static_cast<unsigned>(r.node), 0x700u + r.node);
      out.will_start = false;
    } else {
      note(v, "on the bus, not in the config: tissueq run leaves it alone");
    }
  }
}

}  // namespace tissueq::hal_can
