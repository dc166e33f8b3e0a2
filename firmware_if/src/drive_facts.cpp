#include "tissueq/firmware_if/drive_facts.hpp"

#include <cstdio>

namespace tissueq::firmware_if {

namespace {

struct Watch {
  std::uint16_t index;
  std::uint8_t sub;
};

// The single objects (CiA 301 header, CiA 402); the PDO objects are generated.
constexpr Watch kSingles[] = {
    {0x1000, 0}, {0x1001, 0}, {0x1005, 0}, {0x1006, 0}, {0x1008, 0}, {0x100C, 0}, {0x100D, 0},
    {0x1016, 0}, {0x1016, 1}, {0x1017, 0}, {0x1018, 0}, {0x1018, 1}, {0x1018, 2}, {0x1018, 3},
    {0x1018, 4}, {0x603F, 0}, {0x6040, 0}, {0x6041, 0}, {0x6060, 0}, {0x6061, 0}, {0x6064, 0},
    {0x6065, 0}, {0x607A, 0}, {0x607D, 0}, {0x607D, 1}, {0x607D, 2}, {0x6080, 0}, {0x60C2, 0},
    {0x60C2, 1}, {0x60C2, 2}, {0x60C5, 0}, {0x6502, 0}};
constexpr std::uint8_t kCommSubs[] = {0, 1, 2, 3, 5};
constexpr std::size_t kPdoObjects = 8 * (sizeof kCommSubs + 9);
static_assert(sizeof kSingles / sizeof kSingles[0] + kPdoObjects == DriveFacts::kWatched);

const ObjectFact kAbsentFact{};

std::uint16_t mapping_index(bool rpdo, int n) noexcept {
  return static_cast<std::uint16_t>((rpdo ? 0x1600 : 0x1A00) + n - 1);
}

}  // namespace

const char* to_string(EdsAccess a) noexcept {
  switch (a) {
    case EdsAccess::kAbsent:
      return "absent";
    case EdsAccess::kRo:
      return "ro";
    case EdsAccess::kWo:
      return "wo";
    case EdsAccess::kRw:
      return "rw";
    case EdsAccess::kRwr:
      return "rwr";
    case EdsAccess::kRww:
      return "rww";
    case EdsAccess::kConst:
      return "const";
  }
  return "?";
}

const char* to_string(CspSupport c) noexcept {
  switch (c) {
    case CspSupport::kYes:
      return "yes";
    case CspSupport::kNo:
      return "no";
    default:
      return "unknown";
  }
}

void init_watch_list(DriveFacts& f) noexcept {
  std::size_t k = 0;
  for (const Watch& w : kSingles) {
    f.objects[k] = ObjectFact{};
    f.objects[k].index = w.index;
    f.objects[k++].sub = w.sub;
  }
  for (std::uint16_t base : {0x1400, 0x1800}) {
    for (std::uint16_t p = 0; p < 4; ++p) {
      for (std::uint8_t s : kCommSubs) {
        f.objects[k] = ObjectFact{};
        f.objects[k].index = static_cast<std::uint16_t>(base + p);
        f.objects[k++].sub = s;
      }
      for (std::uint8_t s = 0; s <= 8; ++s) {
        f.objects[k] = ObjectFact{};
        f.objects[k].index = static_cast<std::uint16_t>(base + 0x200 + p);
        f.objects[k++].sub = s;
      }
    }
  }
}

ObjectFact* DriveFacts::find(std::uint16_t index, std::uint8_t sub) noexcept {
  for (ObjectFact& o : objects)
    if (o.index == index && o.sub == sub) return &o;
  return nullptr;
}

bool DriveFacts::watched(std::uint16_t index, std::uint8_t sub) const noexcept {
  for (const ObjectFact& o : objects)
    if (o.index == index && o.sub == sub) return true;
  return false;
}

const ObjectFact& DriveFacts::get(std::uint16_t index, std::uint8_t sub) const noexcept {
  for (const ObjectFact& o : objects)
    if (o.index == index && o.sub == sub) return o;
  return kAbsentFact;
}

CspSupport DriveFacts::csp() const noexcept {
  const ObjectFact& m = get(0x6502, 0);
  if (!m.exists() || !m.has_value || m.node_relative) return CspSupport::kUnknown;
  return (m.value & 0x80u) != 0 ? CspSupport::kYes : CspSupport::kNo;
}

bool DriveFacts::mapping_fixed(bool rpdo, int n) const noexcept {
  if (n < 1 || n > 4) return false;
  const std::uint16_t idx = mapping_index(rpdo, n);
  if (!get(idx, 0).exists()) return false;
  for (std::uint8_t s = 0; s <= 8; ++s) {
    const ObjectFact& o = get(idx, s);
    if (o.exists() && o.writable()) return false;
  }
  return true;
}

std::size_t DriveFacts::declared_mapping(bool rpdo, int n, std::uint32_t* entries) const noexcept {
  if (n < 1 || n > 4 || entries == nullptr) return 0;
  const std::uint16_t idx = mapping_index(rpdo, n);
  const ObjectFact& s0 = get(idx, 0);
  if (!s0.has_value) return 0;
  const std::size_t count = s0.value > 8 ? 8 : s0.value;
  for (std::size_t s = 1; s <= count; ++s)
    entries[s - 1] = get(idx, static_cast<std::uint8_t>(s)).value;
  return count;
}

std::uint8_t DriveFacts::identity_subs() const noexcept {
  std::uint8_t bits = 0;
  for (std::uint8_t s = 0; s <= 4; ++s)
    if (get(0x1018, s).exists()) bits = static_cast<std::uint8_t>(bits | (1u << s));
  return bits;
}

std::uint8_t data_type_bytes(std::uint16_t t) noexcept {
  switch (t) {
    case 0x0001:  // BOOLEAN
    case 0x0002:  // INTEGER8
    case 0x0005:  // UNSIGNED8
      return 1;
    case 0x0003:  // INTEGER16
    case 0x0006:  // UNSIGNED16
      return 2;
    case 0x0010:  // INTEGER24
    case 0x0016:  // UNSIGNED24
      return 3;
    case 0x0004:  // INTEGER32
    case 0x0007:  // UNSIGNED32
    case 0x0008:  // REAL32
      return 4;
    case 0x0012:  // INTEGER40
    case 0x0018:  // UNSIGNED40
      return 5;
    case 0x0013:  // INTEGER48
    case 0x0019:  // UNSIGNED48
      return 6;
    case 0x0014:  // INTEGER56
    case 0x001A:  // UNSIGNED56
      return 7;
    case 0x0011:  // REAL64
    case 0x0015:  // INTEGER64
    case 0x001B:  // UNSIGNED64
      return 8;
    default:
      return 0;
  }
}

WriteCheck check_write(const ObjectFact& o, std::uint16_t index, std::uint8_t sub,
                       std::uint8_t size_bytes) noexcept {
  WriteCheck w;
  auto say = [&](const char* what) {
    std::snprintf(w.reason, sizeof w.reason, "0x%04X:%u %s", index, static_cast<unsigned>(sub),
                  what);
  };
  const std::uint8_t type_bytes = data_type_bytes(o.data_type);
  if (!o.exists()) {
    say("is not in the EDS");
  } else if (o.access == EdsAccess::kConst) {
    say("is const in the EDS");
  } else if (o.access == EdsAccess::kRo) {
    say("is read-only (ro) in the EDS");
  } else if (size_bytes != 0 && type_bytes != 0 && size_bytes != type_bytes) {
    std::snprintf(w.reason, sizeof w.reason, "0x%04X:%u is %u bytes in the EDS, not %u", index,
                  static_cast<unsigned>(sub), static_cast<unsigned>(type_bytes),
                  static_cast<unsigned>(size_bytes));
  } else {
    w.allowed = true;
    std::snprintf(w.reason, sizeof w.reason, "0x%04X:%u is %s in the EDS", index,
                  static_cast<unsigned>(sub), to_string(o.access));
  }
  return w;
}

WriteCheck check_write(const DriveFacts& f, std::uint16_t index, std::uint8_t sub,
                       std::uint8_t size_bytes) noexcept {
  if (!f.watched(index, sub)) {
    WriteCheck w;
    std::snprintf(w.reason, sizeof w.reason, "0x%04X:%u is not in the DriveFacts watch list", index,
                  static_cast<unsigned>(sub));
    return w;
  }
  return check_write(f.get(index, sub), index, sub, size_bytes);
}

}  // namespace tissueq::firmware_if
