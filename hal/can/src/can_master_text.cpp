// CanMaster start-up failure lines (node, object index:sub, SDO abort code and
// its CiA 301 meaning, phase, what to change) and the per-axis interop line.
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
namespace od = fi::od;

const char* object_name(std::uint16_t index, std::uint8_t sub) noexcept {
  if (index >= od::kRpdoComm && index < od::kRpdoComm + 4) return "RPDO communication";
  if (index >= od::kRpdoMapping && index < od::kRpdoMapping + 4) return "RPDO mapping";
  if (index >= od::kTpdoComm && index < od::kTpdoComm + 4) return "TPDO communication";
  if (index >= od::kTpdoMapping && index < od::kTpdoMapping + 4) return "TPDO mapping";
  switch (index) {
    case od::kDeviceType:
      return "device type";
    case od::kSyncPeriod:
      return "communication cycle period";
    case od::kGuardTime:
      return "guard time";
    case od::kLifeTimeFactor:
      return "life time factor";
    case od::kConsumerHeartbeat:
      return "consumer heartbeat time";
    case od::kProducerHeartbeat:
      return "producer heartbeat time";
    case od::kIdentity: {
      static constexpr const char* kSubs[5] = {"identity: entries", "identity: vendor id",
                                               "identity: product code", "identity: revision",
                                               "identity: serial number"};
      return sub < 5 ? kSubs[sub] : "identity";
    }
    case od::kModesOfOperation:
      return "modes of operation";
    case od::kModesDisplay:
      return "modes of operation display";
    case od::kFollowingErrorWindow:
      return "following error window";
    case od::kSoftwareLimits:
      return "software position limit";
    case od::kInterpolationPeriod:
      return "interpolation time period";
    case od::kSupportedModes:
      return "supported drive modes";
    default:
      return "object";
  }
}

// What a deployer changes when `index` fails with `code`.
const char* remedy(std::uint16_t index, std::uint32_t code) noexcept {
  if (code == fi::abort_code::kTimeout)
    return "check arm.axes[].node, the bitrate and the wiring (or arm.sdo_timeout_us)";
  if (index >= od::kRpdoComm && index < od::kTpdoMapping + 4)
    return "the drive's PDO set (its tool or DCF): the cycle needs 0x6040 + 0x607A in one RPDO "
           "and 0x6041 + 0x6064 in one TPDO sent on every SYNC (transmission type 1)";
  switch (index) {
    case od::kDeviceType:
      return "arm.axes[].node: that node must be a CiA 402 drive";
    case od::kIdentity:
      return "the drive lacks the CiA 301 mandatory identity; check arm.axes[].node";
    case od::kProducerHeartbeat:
      return "a drive with a heartbeat producer 0x1017 (tissueq does not use node guarding), "
             "or arm.heartbeat_ms to a value the drive takes";
    case od::kConsumerHeartbeat:
      return "arm.master_heartbeat_ms / master_heartbeat_timeout_ms, or 0 (off)";
    case od::kModesOfOperation:
    case od::kModesDisplay:
      return "a drive that runs CSP (0x6060 = 8) on this axis";
    case od::kInterpolationPeriod:
    case od::kSyncPeriod:
      return "arm.period_us to a period the drive takes";
    case od::kFollowingErrorWindow:
      return "arm.following_error_window";
    case od::kSoftwareLimits:
      return "arm.axes[].min_m / max_m (0x607D)";
    default:
      return "the drive's setting of this object (see its EDS)";
  }
}
}  // namespace

void CanMaster::fail_object(const char* phase, std::size_t a, std::uint16_t index, std::uint8_t sub,
                            const char* what, const char* change) noexcept {
  char line[440];
  std::snprintf(line, sizeof line, "start-up (%s): node %u object 0x%04X:%u (%s) %s; change: %s",
                phase, static_cast<unsigned>(cfg_.axes[a].node), static_cast<unsigned>(index),
                static_cast<unsigned>(sub), object_name(index, sub), what, change);
  fail(line, a, rt::Reason::kProtocol);
}

void CanMaster::fail_sdo_code(const char* phase, std::size_t a, const fi::SdoStep& st,
                              std::uint32_t code, bool mismatch, std::uint32_t got) noexcept {
  char what[200];
  if (mismatch && st.index == od::kDeviceType) {
    std::snprintf(what, sizeof what, "= 0x%08X: not a CiA 402 device (low 16 bits 0x0192)",
                  static_cast<unsigned>(got));
  } else if (mismatch) {
    std::snprintf(what, sizeof what, "read back 0x%X, expected 0x%X (the drive kept another value)",
                  static_cast<unsigned>(got & st.expect_mask), static_cast<unsigned>(st.expect));
  } else if (code == 0) {
    std::snprintf(what, sizeof what, "SDO %s failed: no valid SDO answer",
                  st.write ? "write" : "read");
  } else {
    std::snprintf(what, sizeof what, "SDO %s failed: abort 0x%08X (%s)",
                  st.write ? "write" : "read", static_cast<unsigned>(code), fi::abort_text(code));
  }
  fail_object(phase, a, st.index, st.sub, what, remedy(st.index, mismatch ? 0 : code));
}

void CanMaster::fail_sdo(const char* phase, std::size_t a, const fi::SdoStep& st,
                         const fi::SdoSequencer& seq) noexcept {
  const bool mismatch = seq.client_state() == fi::SdoClient::State::kDone;
  const std::uint32_t code =
      seq.client_state() == fi::SdoClient::State::kProtocolError ? 0 : seq.abort_code();
  fail_sdo_code(phase, a, st, code, mismatch, seq.value(seq.failed_step()));
}

void CanMaster::describe_interop(std::size_t axis, char* buf, std::size_t n) const noexcept {
  if (buf == nullptr || n == 0 || axis >= n_axes()) return;
  const DriveIdentity& id = ident_[axis];
  const DriveInterop& io = interop_[axis];
  char product[12] = "-", revision[12] = "-";
  if (id.has_product_code)
    std::snprintf(product, sizeof product, "0x%08X", static_cast<unsigned>(id.product_code));
  if (id.has_revision)
    std::snprintf(revision, sizeof revision, "0x%08X", static_cast<unsigned>(id.revision));
  char period[48] = "";
  if (io.interpolation_period)
    std::snprintf(period, sizeof period, "0x60C2 = %u x 10^%d s", period_values_[axis],
                  io.period_exponent);
  else
    std::snprintf(period, sizeof period, "no 0x60C2: SYNC period only");
  std::snprintf(
      buf, n, "node %u: vendor 0x%08X product %s revision %s; RPDO%u %s, TPDO%u %s; %s%s%s",
      static_cast<unsigned>(cfg_.axes[axis].node), static_cast<unsigned>(id.vendor_id), product,
      revision, static_cast<unsigned>(io.rpdo),
      io.rpdo_remapped ? "re-mapped" : "as mapped by the drive", static_cast<unsigned>(io.tpdo),
      io.tpdo_remapped ? "re-mapped" : "as mapped by the drive", period,
      io.consumer_heartbeat ? ""
                            : "; no 0x1016: this drive does not supervise the master's heartbeat",
      io.modes_object ? "" : "; no 0x6502 (CSP checked by 0x6060/0x6061)");
}

}  // namespace tissueq::hal_can
