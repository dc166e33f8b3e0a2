// CanMaster start-up: the drive's PDO set read back, the cycle's PDOs chosen
// (any PDO number, any offsets, as the mapping says), their transmission type
// and enable set where writable, then NMT start.
#include <cstdio>

#include "tissueq/hal_can/can_master.hpp"

namespace tissueq::hal_can {

namespace {
namespace od = fi::od;

// The first PDO (1..4) whose mapping carries what the cycle needs, valid ones
// first; 0 when none. `layout` is its layout.
int pick(const fi::PdoReader& r, bool command, fi::PdoLayout& layout) noexcept {
  for (int pass = 0; pass < 2; ++pass) {
    for (int n = 1; n <= 4; ++n) {
      const fi::PdoInfo& p = command ? r.rpdo(n) : r.tpdo(n);
      if (!p.present || (pass == 0 && !p.valid())) continue;
      fi::PdoLayout l;
      if (fi::layout_from_mapping(p.cob_id, p.entries.data(), p.count, l) != fi::Result::kOk)
        continue;
      if (command ? fi::carries_csp_command(l) : fi::carries_csp_feedback(l)) {
        layout = l;
        return n;
      }
    }
  }
  return 0;
}

// "RPDO1 [6040 607A] RPDO2 off [6040 6060] ..." into buf.
void list_pdos(const fi::PdoReader& r, bool command, char* buf, std::size_t n) noexcept {
  std::size_t used = 0;
  buf[0] = '\0';
  for (int k = 1; k <= 4 && used < n; ++k) {
    const fi::PdoInfo& p = command ? r.rpdo(k) : r.tpdo(k);
    if (!p.present) continue;
    int w = std::snprintf(buf + used, n - used, "%s%s%d%s [", used == 0 ? "" : " ",
                          command ? "RPDO" : "TPDO", k, p.valid() ? "" : " off");
    used += w > 0 ? static_cast<std::size_t>(w) : 0;
    for (std::uint8_t i = 0; i < p.count && used < n; ++i) {
      w = std::snprintf(buf + used, n - used, "%s%04X", i == 0 ? "" : " ",
                        static_cast<unsigned>(p.entries[i] >> 16));
      used += w > 0 ? static_cast<std::size_t>(w) : 0;
    }
    if (used < n) {
      w = std::snprintf(buf + used, n - used, "]");
      used += w > 0 ? static_cast<std::size_t>(w) : 0;
    }
  }
}
}  // namespace

bool CanMaster::choose_pdos(std::size_t a) noexcept {
  const fi::PdoReader& r = pdo_reader_[a];
  DriveInterop& io = interop_[a];
  fi::PdoLayout rx, tx;
  io.rpdo = static_cast<std::uint8_t>(pick(r, true, rx));
  io.tpdo = static_cast<std::uint8_t>(pick(r, false, tx));
  if (io.rpdo == 0 || io.tpdo == 0) {
    const bool command = io.rpdo == 0;
    char have[120];
    char what[260];
    list_pdos(r, command, have, sizeof have);
    std::snprintf(what, sizeof what,
                  "no %s carries %s (re-mapping of %s1 refused: abort 0x%08X (%s)); the drive "
                  "maps: %s",
                  command ? "RPDO" : "TPDO",
                  command ? "controlword 0x6040 + target position 0x607A"
                          : "statusword 0x6041 + position actual 0x6064",
                  command ? "RPDO" : "TPDO", static_cast<unsigned>(io.remap_refusal),
                  fi::abort_text(io.remap_refusal), have);
    fail_object("mapping", a, command ? od::kRpdoMapping : od::kTpdoMapping, 0, what,
                command ? "map 0x6040 and 0x607A into one RPDO on the drive (its tool or DCF), "
                          "or allow re-mapping of RPDO1"
                        : "map 0x6041 and 0x6064 into one TPDO on the drive (its tool or DCF), "
                          "or allow re-mapping of TPDO1");
    return false;
  }
  rx_layout_[a] = rx;
  sup_[a].set_feedback_layout(tx);
  build_finish(a, r.rpdo(io.rpdo), r.tpdo(io.tpdo));
  return true;
}

// Transmission type 1 where writable (a read-only type is read back: the
// TPDO's must be 1, every SYNC), the TPDO's event timer off where it exists,
// the chosen PDOs enabled if they are not.
void CanMaster::build_finish(std::size_t a, const fi::PdoInfo& rx, const fi::PdoInfo& tx) noexcept {
  const DriveInterop& io = interop_[a];
  const auto rcomm = static_cast<std::uint16_t>(od::kRpdoComm + io.rpdo - 1);
  const auto tcomm = static_cast<std::uint16_t>(od::kTpdoComm + io.tpdo - 1);
  fi::SdoStep* p = finish_[a].data();
  std::size_t n = 0;
  constexpr std::uint8_t kRef = fi::step_flag::kRefusalOk;
  constexpr std::uint8_t kOpt = fi::step_flag::kOptional;
  // With an EDS only the writes it declares allowed (check_write).
  if (!(io.rpdo == 1 && io.rpdo_remapped) && eds_writes(a, rcomm, 2, 1))
    p[n++] = {true, rcomm, 2, 1, 1, 0, 0, kRef, 0};
  if (!(io.tpdo == 1 && io.tpdo_remapped) && eds_writes(a, tcomm, 2, 1))
    p[n++] = {true, tcomm, 2, 1, 1, 0, 0, kRef, 0};
  if (eds_writes(a, tcomm, 5, 2))
    p[n++] = {true, tcomm, 5, 2, 0, 0, 0, static_cast<std::uint8_t>(kOpt | kRef), 0};
  if (!rx.valid()) p[n++] = {true, rcomm, 1, 4, rx.cob_id & ~od::kPdoInvalid, 0, 0, 0, 0};
  if (!tx.valid()) p[n++] = {true, tcomm, 1, 4, tx.cob_id & ~od::kPdoInvalid, 0, 0, 0, 0};
  p[n++] = {false, tcomm, 2, 0, 0, 0xFF, 1, 0, 0};  // TPDO after every SYNC
  finish_len_[a] = n;
}

bool CanMaster::step_finish(std::uint64_t now_us, fi::Outbox& out) noexcept {
  return step_sequencers("mapping", finish_, now_us, out) == SdoRound::kDone;
}

void CanMaster::step_mapping(std::uint64_t now_us, fi::Outbox& out) noexcept {
  if (!finishing_) {
    bool running = false;
    for (std::size_t a = 0; a < n_axes(); ++a) {
      fi::PdoReader& r = pdo_reader_[a];
      fi::CanFrame tx;
      bool send = false;
      const auto s = r.step(sdo_rx_valid_[a] ? &sdo_rx_[a] : nullptr, now_us, tx, send);
      if (send) out.push(tx);
      if (s == fi::PdoReader::State::kFailed) {
        const fi::SdoStep st{false, r.failed_index(), r.failed_sub(), 0, 0, 0, 0, 0, 0};
        fail_sdo_code("mapping", a, st, r.abort_code(), false);
        return;
      }
      running |= s == fi::PdoReader::State::kRunning;
    }
    if (running) return;
    for (std::size_t a = 0; a < n_axes(); ++a)
      if (!choose_pdos(a)) return;
    start_all(finish_, finish_len_);
    finishing_ = true;
  }
  if (!step_finish(now_us, out) || phase_ == Phase::kFailed) return;
  for (std::size_t a = 0; a < n_axes(); ++a) {
    fi::CanFrame f;
    if (fi::encode_nmt({fi::NmtCommand::kStart, cfg_.axes[a].node}, f) == fi::Result::kOk)
      out.push(f);
  }
  sync(out);  // the first TPDOs carry the actual positions the enable starts from
  phase_ = Phase::kEnable;
  phase_start_us_ = now_us;
  deadline_us_ = now_us + cfg_.enable_timeout_us;
}

}  // namespace tissueq::hal_can
