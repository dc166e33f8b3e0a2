// CanMaster start-up after the boot-up: identity and probe of the optional
// objects, the SDO configuration plan, the PDO set read back and the cycle's
// PDOs chosen (docs/hal_can.md "Drive personalities and interop").
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
namespace od = fi::od;
namespace flag = fi::step_flag;
constexpr std::uint8_t kOpt = flag::kOptional;
constexpr std::uint8_t kRefOk = flag::kRefusalOk;

// The probe plan (identity first: its failures name the identity objects).
enum Probe : std::uint8_t {
  kPDeviceType,
  kPVendor,
  kPProduct,
  kPRevision,
  kPSerial,
  kPModes,
  kPConsumer,
  kPExponentWrite,
  kPExponent,
  kPSyncPeriod,
  kProbeSteps
};

fi::SdoStep rd(std::uint16_t i, std::uint8_t s, std::uint8_t flags = 0) noexcept {
  return fi::SdoStep{false, i, s, 0, 0, 0, 0, flags, 0};
}
fi::SdoStep wr(std::uint16_t i, std::uint8_t s, std::uint8_t size, std::uint32_t v,
               std::uint8_t flags = 0, std::uint8_t group = 0) noexcept {
  return fi::SdoStep{true, i, s, size, v, 0, 0, flags, group};
}
fi::SdoStep check(std::uint16_t i, std::uint8_t s, std::uint32_t mask, std::uint32_t want,
                  std::uint8_t flags = 0) noexcept {
  return fi::SdoStep{false, i, s, 0, 0, mask, want, flags, 0};
}
bool done(const fi::SdoSequencer& q, std::size_t i) noexcept {
  return q.outcome(i) == fi::StepOutcome::kDone;
}
}  // namespace

void CanMaster::start_all(const std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes>& plans,
                          const std::array<std::size_t, hal::kMaxAxes>& lens) noexcept {
  for (std::size_t a = 0; a < n_axes(); ++a)
    seq_[a].start(cfg_.axes[a].node, plans[a].data(), lens[a]);
}

void CanMaster::build_probe(std::size_t a) noexcept {
  fi::SdoStep steps[kProbeSteps];
  steps[kPDeviceType] = check(od::kDeviceType, 0, 0xFFFF, od::kDeviceProfile402);
  steps[kPVendor] = rd(od::kIdentity, 1);  // CiA 301 mandatory
  steps[kPProduct] = rd(od::kIdentity, 2, kOpt);
  steps[kPRevision] = rd(od::kIdentity, 3, kOpt);
  steps[kPSerial] = rd(od::kIdentity, 4, kOpt);
  steps[kPModes] = rd(od::kSupportedModes, 0, kOpt);
  steps[kPConsumer] = rd(od::kConsumerHeartbeat, 0, kOpt);
  // The exponent first: a drive with a fixed one (ms units) refuses the write
  // and the read-back says which exponent 0x60C2:1 must be given in.
  steps[kPExponentWrite] = wr(od::kInterpolationPeriod, 2, 1,
                              static_cast<std::uint8_t>(period_exponent_), kOpt | kRefOk);
  steps[kPExponent] = rd(od::kInterpolationPeriod, 2, kOpt);
  steps[kPSyncPeriod] = rd(od::kSyncPeriod, 0, kOpt);
  // With an EDS, only what it declares (0x1000 and 0x1018:1 are needed:
  // check_eds refused a file without them).
  std::size_t n = 0;
  for (std::uint8_t k = 0; k < kProbeSteps; ++k) {
    const fi::SdoStep& st = steps[k];
    const bool keep =
        st.write ? eds_writes(a, st.index, st.sub, st.size) : eds_reads(a, st.index, st.sub);
    probe_pos_[a][k] = keep ? static_cast<std::uint8_t>(n) : kNoStep;
    if (keep) plan_[a][n++] = st;
  }
  plan_len_[a] = n;
}

std::uint32_t CanMaster::probe_value(std::size_t a, std::uint8_t k) const noexcept {
  return probe_pos_[a][k] == kNoStep ? 0 : seq_[a].value(probe_pos_[a][k]);
}
bool CanMaster::probe_done(std::size_t a, std::uint8_t k) const noexcept {
  return probe_pos_[a][k] != kNoStep && done(seq_[a], probe_pos_[a][k]);
}

CanMaster::SdoRound CanMaster::step_sequencers(
    const char* phase, const std::array<std::array<fi::SdoStep, kPlanCap>, hal::kMaxAxes>& plans,
    std::uint64_t now_us, fi::Outbox& out) noexcept {
  bool running = false;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::CanFrame tx;
    bool send = false;
    const auto s = seq_[a].step(sdo_rx_valid_[a] ? &sdo_rx_[a] : nullptr, now_us, tx, send);
    if (send) out.push(tx);
    if (s == fi::SdoSequencer::State::kFailed) {
      fail_sdo(phase, a, plans[a][seq_[a].failed_step()], seq_[a]);
      return SdoRound::kFailed;
    }
    running |= s == fi::SdoSequencer::State::kRunning;
  }
  return running ? SdoRound::kRunning : SdoRound::kDone;
}

void CanMaster::step_identity(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (step_sequencers("identity", plan_, now_us, out) != SdoRound::kDone) return;
  for (std::size_t a = 0; a < n_axes(); ++a)
    if (!take_probe(a)) return;
  for (std::size_t a = 0; a < n_axes(); ++a) build_plan(a);
  start_all(plan_, plan_len_);
  phase_ = Phase::kConfigure;
  step_configure(now_us, out);
}

// The identity pins of the config (arm.axes[].expect); false: refused.
bool CanMaster::check_expect(std::size_t a) noexcept {
  const DriveIdentity& id = ident_[a];
  const IdentityExpect& e = cfg_.axes[a].expect;
  char what[200];
  char change[160];
  const struct {
    const std::optional<std::uint32_t>& want;
    bool has;
    std::uint32_t got;
    std::uint8_t sub;
    const char* field;
  } pins[3] = {{e.vendor_id, true, id.vendor_id, 1, "vendor_id"},
               {e.product_code, id.has_product_code, id.product_code, 2, "product_code"},
               {e.revision, id.has_revision, id.revision, 3, "revision"}};
  for (const auto& p : pins) {
    if (!p.want || (p.has && p.got == *p.want)) continue;
    if (p.has)
      std::snprintf(what, sizeof what, "= 0x%08X, expected 0x%08X", static_cast<unsigned>(p.got),
                    static_cast<unsigned>(*p.want));
    else
      std::snprintf(what, sizeof what, "absent (the drive has no such identity entry)");
    std::snprintf(change, sizeof change, "arm.axes[%zu].expect.%s (or the drive on node %u)", a,
                  p.field, static_cast<unsigned>(cfg_.axes[a].node));
    fail_object("identity", a, od::kIdentity, p.sub, what, change);
    return false;
  }
  return true;
}

// The probe's answers: identity (compared only where the config asks), CSP
// support, heartbeat consumer, interpolation period. false: refused.
bool CanMaster::take_probe(std::size_t a) noexcept {
  DriveIdentity& id = ident_[a];
  DriveInterop& io = interop_[a];
  id.device_type = probe_value(a, kPDeviceType);
  id.vendor_id = probe_value(a, kPVendor);
  id.has_product_code = probe_done(a, kPProduct);
  id.has_revision = probe_done(a, kPRevision);
  id.has_serial = probe_done(a, kPSerial);
  id.product_code = probe_value(a, kPProduct);
  id.revision = probe_value(a, kPRevision);
  id.serial = probe_value(a, kPSerial);
  io.modes_object = probe_done(a, kPModes);
  io.supported_modes = probe_value(a, kPModes);
  // An object the EDS declares but not writable is one the plan cannot set:
  // taken as absent (0x60C2 then falls under arm.allow_sync_only).
  io.consumer_heartbeat = probe_done(a, kPConsumer) && eds_writes(a, od::kConsumerHeartbeat, 1, 4);
  io.interpolation_period =
      probe_done(a, kPExponent) && eds_writes(a, od::kInterpolationPeriod, 1, 1);
  io.period_exponent = static_cast<std::int8_t>(probe_value(a, kPExponent) & 0xFF);
  io.sync_period = probe_done(a, kPSyncPeriod) && eds_writes(a, od::kSyncPeriod, 0, 4);
  if (!check_expect(a)) return false;
  char what[200];
  char change[160];
  if (io.modes_object && (io.supported_modes & od::kModeBitCsp) == 0) {
    std::snprintf(what, sizeof what,
                  "= 0x%08X has no CSP bit (bit 7): the drive cannot run cyclic synchronous "
                  "position mode (0x6060 = 8)",
                  static_cast<unsigned>(io.supported_modes));
    std::snprintf(change, sizeof change,
                  "a drive or firmware with CSP for arm.axes[%zu] (tissueq runs CiA 402 axes in "
                  "CSP only)",
                  a);
    fail_object("identity", a, od::kSupportedModes, 0, what, change);
    return false;
  }
  if (!io.consumer_heartbeat && cfg_.require_drive_supervision) {
    fail_object("identity", a, od::kConsumerHeartbeat, 0,
                "absent: the drive cannot supervise the master's heartbeat",
                "arm.require_drive_supervision: false (the drive then runs unsupervised), or a "
                "drive with 0x1016");
    return false;
  }
  if (!io.interpolation_period && !cfg_.allow_sync_only) {
    fail_object("identity", a, od::kInterpolationPeriod, 2,
                "absent: the drive has no interpolation time period",
                "arm.allow_sync_only: true (the drive interpolates over the SYNC period), or a "
                "drive with 0x60C2");
    return false;
  }
  if (io.interpolation_period) {
    // The period as value x 10^exponent s in the exponent the drive keeps.
    std::uint64_t v = cfg_.period_us;
    int ex = io.period_exponent + 6;
    for (; ex > 0 && v % 10 == 0; --ex) v /= 10;
    for (; ex < 0 && v <= 255; ++ex) v *= 10;
    if (ex != 0 || v == 0 || v > 255) {
      std::snprintf(what, sizeof what,
                    "= %d is fixed: a period of %u us is no whole value x 10^%d s in 1..255",
                    io.period_exponent, static_cast<unsigned>(cfg_.period_us), io.period_exponent);
      fail_object("identity", a, od::kInterpolationPeriod, 2, what,
                  "arm.period_us to a period the drive's unit expresses");
      return false;
    }
    period_values_[a] = static_cast<std::uint8_t>(v);
  }
  return true;
}

// The SDO configuration plan, from what the probe found: PDO1 re-mapping per
// CiA 301 (disable, sub 0 = 0, entries, sub 0 = 2, type 1, enable; a refused
// write ends that PDO's group: its mapping is then used as the drive has it),
// heartbeat, guarding off, CSP, period, window, limits, then the read-backs.
void CanMaster::build_plan(std::size_t a) noexcept {
  const DriveInterop& io = interop_[a];
  fi::SdoStep* p = plan_[a].data();
  std::size_t n = plan_remap(a, p);
  std::int32_t lo = 0, hi = 0;
  limit_counts(cfg_.axes[a], lo, hi);
  const bool master_hb = cfg_.master_heartbeat_ms != 0;
  const std::uint32_t consumer =
      master_hb ? (static_cast<std::uint32_t>(cfg_.master_node) << 16) | consumer_time_ms(cfg_)
                : 0u;
  p[n++] = wr(od::kProducerHeartbeat, 0, 2, cfg_.heartbeat_ms);
  if (io.consumer_heartbeat) p[n++] = wr(od::kConsumerHeartbeat, 1, 4, consumer);
  // Heartbeat, not guarding.
  if (eds_writes(a, od::kGuardTime, 0, 2)) p[n++] = wr(od::kGuardTime, 0, 2, 0, kOpt);
  if (eds_writes(a, od::kLifeTimeFactor, 0, 1)) p[n++] = wr(od::kLifeTimeFactor, 0, 1, 0, kOpt);
  p[n++] = wr(od::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(od::kModeCsp));
  p[n++] = check(od::kModesDisplay, 0, 0xFF, static_cast<std::uint8_t>(od::kModeCsp));
  if (io.interpolation_period) p[n++] = wr(od::kInterpolationPeriod, 1, 1, period_values_[a]);
  if (io.sync_period) p[n++] = wr(od::kSyncPeriod, 0, 4, cfg_.period_us);
  const bool window = eds_writes(a, od::kFollowingErrorWindow, 0, 4);
  const bool limits =
      eds_writes(a, od::kSoftwareLimits, 1, 4) && eds_writes(a, od::kSoftwareLimits, 2, 4);
  if (window) p[n++] = wr(od::kFollowingErrorWindow, 0, 4, cfg_.following_error_window, kOpt);
  if (limits) {
    p[n++] = wr(od::kSoftwareLimits, 1, 4, static_cast<std::uint32_t>(lo), kOpt);
    p[n++] = wr(od::kSoftwareLimits, 2, 4, static_cast<std::uint32_t>(hi), kOpt);
  }
  // Read every configured value back (a drive may clamp or ignore a value and
  // still confirm the write).
  p[n++] = check(od::kProducerHeartbeat, 0, 0xFFFF, cfg_.heartbeat_ms);
  if (io.consumer_heartbeat) p[n++] = check(od::kConsumerHeartbeat, 1, 0xFFFFFFFFu, consumer);
  if (io.interpolation_period) {
    p[n++] = check(od::kInterpolationPeriod, 1, 0xFF, period_values_[a]);
    p[n++] =
        check(od::kInterpolationPeriod, 2, 0xFF, static_cast<std::uint8_t>(io.period_exponent));
  }
  if (io.sync_period) p[n++] = check(od::kSyncPeriod, 0, 0xFFFFFFFFu, cfg_.period_us);
  if (window)
    p[n++] = check(od::kFollowingErrorWindow, 0, 0xFFFFFFFFu, cfg_.following_error_window, kOpt);
  if (limits) {
    p[n++] = check(od::kSoftwareLimits, 1, 0xFFFFFFFFu, static_cast<std::uint32_t>(lo), kOpt);
    p[n++] = check(od::kSoftwareLimits, 2, 0xFFFFFFFFu, static_cast<std::uint32_t>(hi), kOpt);
  }
  plan_len_[a] = n;
}

void CanMaster::step_configure(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (step_sequencers("configure", plan_, now_us, out) != SdoRound::kDone) return;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    // Which PDO1 re-mapping went through (every step of its group done).
    const fi::SdoSequencer& q = seq_[a];
    DriveInterop& io = interop_[a];
    io.rpdo_remapped = remap_last_[a][0] != kNoStep && done(q, remap_last_[a][0]);
    io.tpdo_remapped = remap_last_[a][1] != kNoStep && done(q, remap_last_[a][1]);
    for (std::size_t i = 0; i < remap_steps_[a] && io.remap_refusal == 0; ++i)
      if (q.outcome(i) == fi::StepOutcome::kRefused) io.remap_refusal = q.value(i);
    // A PDO1 re-mapped is read back alone; otherwise every PDO of that
    // direction (or the one the EDS declares with the cycle's objects) is
    // read to find one whose mapping carries the cycle.
    const std::uint8_t mask =
        static_cast<std::uint8_t>((io.rpdo_remapped ? 0x01 : read_back_mask(a, true)) |
                                  (io.tpdo_remapped ? 0x10 : read_back_mask(a, false) << 4));
    pdo_reader_[a].start(cfg_.axes[a].node, mask);
  }
  finishing_ = false;
  phase_ = Phase::kMapping;
  step_mapping(now_us, out);
}

}  // namespace tissueq::hal_can
