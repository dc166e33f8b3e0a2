// CiA 306 interpretation of the raw INI sections: file and device info, the
// object lists, the object dictionary entries, DCF commissioning; every odd
// entry becomes a warning naming file:line, section and key.
#include "tissueq/firmware_if/eds.hpp"

#include <cctype>
#include <set>

#include "eds_raw.hpp"

namespace tissueq::firmware_if::eds {

bool hex_digits(std::string_view s, std::size_t n_min, std::size_t n_max, unsigned& out) {
  if (s.size() < n_min || s.size() > n_max) return false;
  unsigned v = 0;
  for (char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
    v = v * 16 +
        static_cast<unsigned>(std::isdigit(static_cast<unsigned char>(c))
                                  ? c - '0'
                                  : std::tolower(static_cast<unsigned char>(c)) - 'a' + 10);
  }
  out = v;
  return true;
}

std::string to_hex4(unsigned v) {
  static const char* d = "0123456789ABCDEF";
  return std::string{d[(v >> 12) & 15], d[(v >> 8) & 15], d[(v >> 4) & 15], d[v & 15]};
}

bool is_string_type(std::uint16_t t) {
  return t == 0x0009 || t == 0x000A || t == 0x000B || t == 0x000F;
}

EdsAccess parse_access(std::string_view s) {
  const std::string a = lower(s);
  if (a == "ro") return EdsAccess::kRo;
  if (a == "wo") return EdsAccess::kWo;
  if (a == "rw") return EdsAccess::kRw;
  if (a == "rwr") return EdsAccess::kRwr;
  if (a == "rww") return EdsAccess::kRww;
  if (a == "const") return EdsAccess::kConst;
  return EdsAccess::kAbsent;
}

bool Interpreter::number(const RawSection& s, const RawKey& k, std::int64_t& out, bool* node) {
  bool uses = false;
  if (!parse_number(k.value, e_.node_id, out, uses)) {
    warn(s, &k, "'" + k.value + "' is not a number (decimal, 0x hex or 0 octal)");
    return false;
  }
  if (node != nullptr) *node = uses && e_.node_id == 0;
  return true;
}

void Interpreter::ignore_known(const RawSection& s, std::initializer_list<const char*> known) {
  for (const RawKey& k : s.keys) {
    bool ok = false;
    for (const char* n : known) ok = ok || iequal(k.key, n);
    if (!ok) warn(s, &k, "unknown key: ignored");
  }
}

void Interpreter::file_info(const RawSection& s) {
  FileInfo& f = e_.file_info;
  auto text = [&](const char* k, std::string& out) {
    if (const RawKey* r = s.get(k)) out = r->value;
  };
  text("FileName", f.file_name);
  text("FileVersion", f.file_version);
  text("FileRevision", f.file_revision);
  text("EDSVersion", f.eds_version);
  text("Description", f.description);
  text("CreatedBy", f.created_by);
  ignore_known(s, {"FileName", "FileVersion", "FileRevision", "EDSVersion", "Description",
                   "CreationTime", "CreationDate", "CreatedBy", "ModificationTime",
                   "ModificationDate", "ModifiedBy", "LastEDS"});
}

void Interpreter::device_info(const RawSection& s) {
  DeviceInfo& d = e_.device_info;
  auto text = [&](const char* k, std::string& out) {
    if (const RawKey* r = s.get(k)) out = r->value;
  };
  text("VendorName", d.vendor_name);
  text("ProductName", d.product_name);
  text("OrderCode", d.order_code);
  auto u32 = [&](const char* k, std::optional<std::uint32_t>& out) {
    const RawKey* r = s.get(k);
    std::int64_t v = 0;
    if (r == nullptr || !number(s, *r, v)) return;
    if (v >= 0 && v <= 0xFFFFFFFFll)
      out = static_cast<std::uint32_t>(v);
    else
      warn(s, r, "not an UNSIGNED32");
  };
  u32("VendorNumber", d.vendor_number);
  u32("ProductNumber", d.product_number);
  u32("RevisionNumber", d.revision_number);
  unsigned_key(s, "Granularity", d.granularity, 64);
  unsigned_key(s, "NrOfRXPDO", d.nr_of_rxpdo, 512);
  unsigned_key(s, "NrOfTXPDO", d.nr_of_txpdo, 512);
  unsigned_key(s, "SimpleBootUpMaster", d.simple_boot_up_master, 1);
  unsigned_key(s, "SimpleBootUpSlave", d.simple_boot_up_slave, 1);
  unsigned_key(s, "DynamicChannelsSupported", d.dynamic_channels_supported, 1);
  unsigned_key(s, "GroupMessaging", d.group_messaging, 1);
  unsigned_key(s, "LSS_Supported", d.lss_supported, 1);
  ignore_known(s, {"VendorName",
                   "VendorNumber",
                   "ProductName",
                   "ProductNumber",
                   "RevisionNumber",
                   "OrderCode",
                   "BaudRate_10",
                   "BaudRate_20",
                   "BaudRate_50",
                   "BaudRate_125",
                   "BaudRate_250",
                   "BaudRate_500",
                   "BaudRate_800",
                   "BaudRate_1000",
                   "SimpleBootUpMaster",
                   "SimpleBootUpSlave",
                   "Granularity",
                   "DynamicChannelsSupported",
                   "CompactPDO",
                   "GroupMessaging",
                   "NrOfRXPDO",
                   "NrOfTXPDO",
                   "LSS_Supported",
                   "LSS_Type",
                   "CANopenSafetySupported"});
}

void Interpreter::commissioning(const RawSection& s) {
  e_.dcf = true;
  const RawKey* k = s.get("NodeID");
  std::int64_t v = 0;
  if (k != nullptr && number(s, *k, v)) {
    if (v >= 1 && v <= 127)
      e_.node_id = static_cast<std::uint8_t>(v);
    else
      warn(s, k, "NodeID " + k->value + " outside 1..127");
  }
  ignore_known(s, {"NodeID", "NodeName", "Baudrate", "NetNumber", "NetworkName", "CANopenManager",
                   "LSS_SerialNumber", "NodeRefd"});
}

void Interpreter::object_list(const RawSection& s, std::vector<std::uint16_t>& list) {
  std::int64_t n = -1;
  const RawKey* count = s.get("SupportedObjects");
  if (count == nullptr || !number(s, *count, n) || n < 0 || n > 0xFFFF) {
    warn(s, count, "SupportedObjects missing or not a count 0..65535");
    n = -1;
  }
  std::set<std::int64_t> seen;
  for (const RawKey& k : s.keys) {
    if (&k == count || iequal(k.key, "SupportedObjects")) continue;
    std::int64_t pos = 0, idx = 0;
    bool uses = false;
    if (!parse_number(k.key, 0, pos, uses) || uses || pos < 1 || (n >= 0 && pos > n)) {
      warn(s, &k, "not an entry number 1..SupportedObjects: ignored");
      continue;
    }
    if (!number(s, k, idx)) continue;
    if (idx < 1 || idx > 0xFFFF) {
      warn(s, &k, "not an object index 0x0001..0xFFFF");
      continue;
    }
    seen.insert(pos);
    list.push_back(static_cast<std::uint16_t>(idx));
  }
  if (n >= 0 && static_cast<std::int64_t>(seen.size()) != n)
    warn(s, count,
         "SupportedObjects=" + std::to_string(n) + " but " + std::to_string(seen.size()) +
             " entries given");
}

void Interpreter::run() {
  for (const RawSection& s : raw_.sections)  // NodeID first: it resolves $NODEID
    if (lower(s.name) == "devicecomissioning") commissioning(s);
  std::vector<const RawSection*> subs;
  for (const RawSection& s : raw_.sections) {
    const std::string n = lower(s.name);
    unsigned index = 0, sub = 0;
    if (n == "fileinfo") {
      file_info(s);
    } else if (n == "deviceinfo") {
      device_info(s);
    } else if (n == "mandatoryobjects") {
      object_list(s, e_.mandatory);
    } else if (n == "optionalobjects") {
      object_list(s, e_.optional);
    } else if (n == "manufacturerobjects") {
      object_list(s, e_.manufacturer);
    } else if (n == "devicecomissioning" || n == "dummyusage" || n == "comments" || n == "tools") {
    } else if (hex_digits(n, 4, 4, index)) {
      object_section(s, static_cast<std::uint16_t>(index), -1);
    } else if (n.size() > 7 && hex_digits(n.substr(0, 4), 4, 4, index) &&
               n.compare(4, 3, "sub") == 0 && hex_digits(n.substr(7), 1, 2, sub)) {
      subs.push_back(&s);  // after every header, so each finds its object
    } else {
      warn(s, nullptr, "section not read (unknown to this reader)");
    }
  }
  for (const RawSection* s : subs) {
    unsigned index = 0, sub = 0;
    hex_digits(s->name.substr(0, 4), 4, 4, index);
    hex_digits(s->name.substr(7), 1, 2, sub);
    object_section(*s, static_cast<std::uint16_t>(index), static_cast<int>(sub));
  }
  check_objects();
}

EdsLoad parse_eds(std::string_view text, const std::string& source, std::uint8_t node_id) {
  EdsLoad r;
  r.eds.source = source;
  r.eds.node_id = node_id;
  RawFile raw;
  collect(text, raw);
  r.eds.warnings = raw.warnings;
  if (raw.index.count("deviceinfo") == 0) {
    r.error = source + ": not an EDS/DCF: no [DeviceInfo] section";
    return r;
  }
  Interpreter(raw, r.eds).run();
  if (r.eds.entries.empty()) {
    r.error = source + ": not an EDS/DCF: no object sections ([1000], [1018sub1], ...)";
    return r;
  }
  r.ok = true;
  return r;
}

EdsLoad load_eds(const std::string& path, std::uint8_t node_id) {
  std::string text;
  EdsLoad r;
  if (!read_file(path, text, r.error)) return r;
  return parse_eds(text, path, node_id);
}

}  // namespace tissueq::firmware_if::eds
