// Drive: the object dictionary of each personality, and the segmented upload
// of the device name 0x1008.
#include <cstdint>
#include <cstring>

#include "tissueq/firmware_if/drive.hpp"
#include "tissueq/firmware_if/sdo.hpp"

namespace tissueq::firmware_if {

namespace {
constexpr std::uint32_t u32(std::int32_t v) noexcept {
  return static_cast<std::uint32_t>(v);
}

// The usual CiA 402 default mappings (drive-variety.md): RPDO1 6040; RPDO2
// 6040+6060; RPDO3 6040+607A; RPDO4 none here (60FF is not in this drive);
// TPDO1 6041; TPDO2 6041+6061; TPDO3 6041+6064; TPDO4 6041+606C.
void fixed_402_mapping(ObjectDictionary& d, std::uint8_t node, bool no_rtr) noexcept {
  const std::uint32_t cw = od::map_entry(od::kControlword, 0, 16);
  const std::uint32_t sw = od::map_entry(od::kStatusword, 0, 16);
  const std::uint32_t rx[4][2] = {{cw, 0},
                                  {cw, od::map_entry(od::kModesOfOperation, 0, 8)},
                                  {cw, od::map_entry(od::kTargetPosition, 0, 32)},
                                  {0, 0}};
  const std::uint32_t tx[4][2] = {{sw, 0},
                                  {sw, od::map_entry(od::kModesDisplay, 0, 8)},
                                  {sw, od::map_entry(od::kPositionActual, 0, 32)},
                                  {sw, od::map_entry(od::kVelocityActual, 0, 32)}};
  for (std::uint16_t p = 0; p < 4; ++p) {
    // PDO1 and PDO3 valid at boot, event-driven (255); PDO2 and 4 disabled.
    const bool valid = p == 0 || p == 2;
    const std::uint32_t off = valid ? 0 : od::kPdoInvalid;
    d.set(od::kRpdoComm + p, 1, off | (cob::rpdo(p + 1) + node));
    d.set(od::kTpdoComm + p, 1, off | (no_rtr ? od::kPdoNoRtr : 0) | (cob::tpdo(p + 1) + node));
    d.set(od::kRpdoComm + p, 2, 255);
    d.set(od::kTpdoComm + p, 2, 255);
    const std::uint8_t nr = rx[p][0] == 0 ? 0 : (rx[p][1] == 0 ? 1 : 2);
    const std::uint8_t nt = tx[p][1] == 0 ? 1 : 2;
    d.set(od::kRpdoMapping + p, 0, nr);
    d.set(od::kTpdoMapping + p, 0, nt);
    for (std::uint8_t s = 1; s <= 2; ++s) {
      d.set(od::kRpdoMapping + p, s, rx[p][s - 1]);
      d.set(od::kTpdoMapping + p, s, tx[p][s - 1]);
    }
    // Const mapping, read-only COB-IDs: only the transmission type may change.
    d.find(od::kRpdoComm + p, 1)->access = Access::kReadOnly;
    d.find(od::kTpdoComm + p, 1)->access = Access::kReadOnly;
    for (std::uint8_t s = 0; s <= 8; ++s) {
      d.find(od::kRpdoMapping + p, s)->access = Access::kReadOnly;
      d.find(od::kTpdoMapping + p, s)->access = Access::kReadOnly;
    }
  }
}
}  // namespace

void Drive::build_dictionary() noexcept {
  const std::uint8_t n = cfg_.node;
  const Traits& t = traits_;
  od_.clear();
  // Device type: profile 402 in the low 16 bits, 0x0002 = servo drive.
  od_.add(od::kDeviceType, 0, 32, Access::kReadOnly, 0x00020000u | od::kDeviceProfile402);
  od_.add(od::kErrorRegister, 0, 8, Access::kReadOnly, 0);
  if (t.ms_period) od_.add(od::kSyncPeriod, 0, 32, Access::kReadWrite, 0);
  if (t.guarding) {
    od_.add(od::kGuardTime, 0, 16, Access::kReadWrite, 0);
    od_.add(od::kLifeTimeFactor, 0, 8, Access::kReadWrite, 0);
  }
  if (t.consumer_heartbeat) {
    od_.add(od::kConsumerHeartbeat, 0, 8, Access::kReadOnly, 1);
    od_.add(od::kConsumerHeartbeat, 1, 32, Access::kReadWrite, 0);  // (node << 16) | ms
  }
  const std::uint16_t hb = t.boot_heartbeat_ms != 0 ? t.boot_heartbeat_ms : cfg_.heartbeat_ms;
  od_.add(od::kProducerHeartbeat, 0, 16, Access::kReadWrite, hb);
  const std::uint32_t ident[4] = {cfg_.vendor_id, cfg_.product_code, cfg_.revision, n};
  od_.add(od::kIdentity, 0, 8, Access::kReadOnly, t.identity_subs);
  for (std::uint8_t s = 1; s <= t.identity_subs && s <= 4; ++s)
    od_.add(od::kIdentity, s, 32, Access::kReadOnly, ident[s - 1]);  // sub 4: serial = node
  const std::uint32_t no_rtr = t.tpdo_no_rtr ? od::kPdoNoRtr : 0;
  for (std::uint16_t p = 0; p < 4; ++p) {
    // CiA 301 defaults: PDO1 valid, PDO2..4 disabled; default COB-IDs; type 255.
    const std::uint32_t invalid = p == 0 ? 0 : od::kPdoInvalid;
    od_.add(od::kRpdoComm + p, 0, 8, Access::kReadOnly, 2);
    od_.add(od::kRpdoComm + p, 1, 32, Access::kReadWrite, invalid | (cob::rpdo(p + 1) + n));
    od_.add(od::kRpdoComm + p, 2, 8, Access::kReadWrite, 255);
    od_.add(od::kTpdoComm + p, 0, 8, Access::kReadOnly, t.event_timer ? 5 : 2);
    od_.add(od::kTpdoComm + p, 1, 32, Access::kReadWrite,
            invalid | no_rtr | (cob::tpdo(p + 1) + n));
    od_.add(od::kTpdoComm + p, 2, 8, Access::kReadWrite, 1);
    if (t.event_timer) {  // inhibit time (100 us) and event timer (ms); no sub 4
      od_.add(od::kTpdoComm + p, 3, 16, Access::kReadWrite, 300);
      od_.add(od::kTpdoComm + p, 5, 16, Access::kReadWrite, 100);
    }
    od_.add(od::kRpdoMapping + p, 0, 8, Access::kReadWrite, 0);
    od_.add(od::kTpdoMapping + p, 0, 8, Access::kReadWrite, 0);
    for (std::uint8_t s = 1; s <= 8; ++s) {
      od_.add(od::kRpdoMapping + p, s, 32, Access::kReadWrite, 0);
      od_.add(od::kTpdoMapping + p, s, 32, Access::kReadWrite, 0);
    }
  }
  // Power-on mapping = the default CSP mapping (the master re-writes it anyway).
  od_.set(od::kRpdoMapping, 0, 2);
  od_.set(od::kRpdoMapping, 1, od::map_entry(od::kControlword, 0, 16));
  od_.set(od::kRpdoMapping, 2, od::map_entry(od::kTargetPosition, 0, 32));
  od_.set(od::kRpdoComm, 2, 1);
  od_.set(od::kTpdoMapping, 0, 2);
  od_.set(od::kTpdoMapping, 1, od::map_entry(od::kStatusword, 0, 16));
  od_.set(od::kTpdoMapping, 2, od::map_entry(od::kPositionActual, 0, 32));
  if (t.fixed_mapping) fixed_402_mapping(od_, n, t.tpdo_no_rtr);
  const auto pos = u32(static_cast<std::int32_t>(pos_));
  od_.add(od::kControlword, 0, 16, Access::kReadWrite, 0, Mappable::kRpdo);
  od_.add(od::kStatusword, 0, 16, Access::kReadOnly, 0, Mappable::kTpdo);
  od_.add(od::kModesOfOperation, 0, 8, t.mode_write_only ? Access::kWriteOnly : Access::kReadWrite,
          0, Mappable::kRpdo);
  od_.add(od::kModesDisplay, 0, 8, Access::kReadOnly, 0, Mappable::kTpdo);
  od_.add(od::kPositionActual, 0, 32, Access::kReadOnly, pos, Mappable::kTpdo);
  if (t.limits) {
    od_.add(od::kFollowingErrorWindow, 0, 32, Access::kReadWrite, cfg_.following_error_window);
    od_.add(od::kVelocityActual, 0, 32, Access::kReadOnly, 0, Mappable::kTpdo);
  }
  od_.add(od::kTargetPosition, 0, 32, Access::kReadWrite, pos, Mappable::kRpdo);
  if (t.limits) {
    od_.add(od::kSoftwareLimits, 0, 8, Access::kReadOnly, 2);
    od_.add(od::kSoftwareLimits, 1, 32, Access::kReadWrite, 0);  // min = max = 0: no limits
    od_.add(od::kSoftwareLimits, 2, 32, Access::kReadWrite, 0);
    od_.add(od::kMaxMotorSpeed, 0, 32, Access::kReadWrite, cfg_.max_speed);
  }
  if (t.interpolation_period) {
    od_.add(od::kInterpolationPeriod, 0, 8, Access::kReadOnly, 2);
    od_.add(od::kInterpolationPeriod, 1, 8, Access::kReadWrite, 1);  // 1 x 10^-3 s
    od_.add(od::kInterpolationPeriod, 2, 8, t.ms_period ? Access::kReadOnly : Access::kReadWrite,
            u32(-3));
  }
  if (t.limits) od_.add(od::kMaxAcceleration, 0, 32, Access::kReadWrite, cfg_.max_acceleration);
  if (t.modes_object)
    od_.add(od::kSupportedModes, 0, 32, Access::kReadOnly, t.csp ? kModesWithCsp : kModesNoCsp);
}

// CiA 301 §7.2.4.3.4..7, server side of a segmented upload: initiate response
// 0x41 (scs 2, e = 0, s = 1, size in bytes 4..7), then per upload segment
// request (ccs 3, toggle bit 4) one segment of up to 7 bytes (scs 0, toggle,
// n = unused bytes in bits 3..1, c = last in bit 0).
bool Drive::on_segmented(const CanFrame& f, Outbox& out) noexcept {
  const std::uint8_t cs = f.data[0] >> 5;
  const std::uint16_t index = get_u16(f.data + 1);
  CanFrame tx;
  tx.id = cob::kSdoTx + cfg_.node;
  tx.len = 8;
  auto abort = [&](std::uint32_t code) {
    seg_active_ = false;
    tx.data[0] = 0x80;
    put_u32(tx.data + 4, code);
    out.push(tx);
  };
  if (cs == 2 && traits_.device_name && index == od::kDeviceName) {
    for (int i = 1; i < 4; ++i) tx.data[i] = f.data[i];
    if (f.data[3] != 0) {
      abort(abort_code::kNoSubIndex);
      return true;
    }
    tx.data[0] = 0x41;
    put_u32(tx.data + 4, static_cast<std::uint32_t>(std::strlen(kDeviceName)));
    seg_active_ = true;
    seg_toggle_ = 0;
    seg_pos_ = 0;
    out.push(tx);
    return true;
  }
  if (cs != 3) return false;  // not an upload segment request
  const std::uint8_t toggle = (f.data[0] >> 4) & 1;
  if (!seg_active_) {
    abort(abort_code::kCommandSpecifier);
    return true;
  }
  if (toggle != seg_toggle_) {
    abort(abort_code::kToggleBit);
    return true;
  }
  const std::size_t total = std::strlen(kDeviceName);
  const std::size_t left = total - seg_pos_;
  const std::size_t take = left < 7 ? left : 7;
  for (std::size_t i = 0; i < take; ++i)
    tx.data[1 + i] = static_cast<std::uint8_t>(kDeviceName[seg_pos_ + i]);
  seg_pos_ = static_cast<std::uint8_t>(seg_pos_ + take);
  const bool last = seg_pos_ >= total;
  tx.data[0] = static_cast<std::uint8_t>((toggle << 4) | ((7 - take) << 1) | (last ? 1 : 0));
  seg_toggle_ ^= 1;
  if (last) seg_active_ = false;
  out.push(tx);
  return true;
}

}  // namespace tissueq::firmware_if
