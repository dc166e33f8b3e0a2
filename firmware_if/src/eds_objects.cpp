// CiA 306 object sections: [IIII] and [IIIIsubS] entries, ARRAY/RECORD headers,
// CompactSubObj, and the cross-checks (SubNumber, the object lists).
#include <set>

#include "eds_raw.hpp"

namespace tissueq::firmware_if::eds {

void Interpreter::entry_keys(const RawSection& s, Entry& en) {
  const RawKey* k = nullptr;
  std::int64_t v = 0;
  if ((k = s.get("ParameterName")) != nullptr) en.parameter_name = k->value;
  if ((k = s.get("ObjectType")) != nullptr && number(s, *k, v)) {
    if (v == 2 || v == 7 || v == 8 || v == 9)
      en.object_type = static_cast<std::uint8_t>(v);
    else
      warn(s, k, "ObjectType " + k->value + " is not DOMAIN (2), VAR (7), ARRAY (8), RECORD (9)");
  }
  if ((k = s.get("DataType")) != nullptr && number(s, *k, v)) {
    if (v >= 1 && v <= 0xFFFF)
      en.data_type = static_cast<std::uint16_t>(v);
    else
      warn(s, k, "DataType " + k->value + " is not a data type index");
  }
  if ((k = s.get("AccessType")) != nullptr) {
    en.access = parse_access(k->value);
    if (en.access == EdsAccess::kAbsent)
      warn(s, k, "AccessType '" + k->value + "' is not ro, wo, rw, rwr, rww or const");
  }
  if ((k = s.get("PDOMapping")) != nullptr && number(s, *k, v)) {
    if (v == 0 || v == 1)
      en.pdo_mapping = v == 1;
    else
      warn(s, k, "PDOMapping " + k->value + " is not 0 or 1");
  }
  auto value = [&](const char* key, std::optional<std::int64_t>& out, bool keep_text) {
    const RawKey* r = s.get(key);
    if (r == nullptr || r->value.empty()) return;
    if (keep_text) en.default_text = r->value;
    if (is_string_type(en.data_type)) return;
    bool node = false;
    if (number(s, *r, v, &node)) {
      out = v;
      en.node_relative = en.node_relative || node;
    }
  };
  value("DefaultValue", en.default_value, true);
  value("ParameterValue", en.parameter_value, false);
  value("LowLimit", en.low_limit, false);
  value("HighLimit", en.high_limit, false);
  const std::optional<std::int64_t> d = en.parameter_value ? en.parameter_value : en.default_value;
  if (d && !en.node_relative &&
      ((en.low_limit && *d < *en.low_limit) || (en.high_limit && *d > *en.high_limit)))
    warn(s, s.get(en.parameter_value ? "ParameterValue" : "DefaultValue"),
         "value outside LowLimit..HighLimit");
  ignore_known(
      s, {"ParameterName", "ObjectType", "DataType", "AccessType", "DefaultValue", "PDOMapping",
          "LowLimit", "HighLimit", "ParameterValue", "SubNumber", "CompactSubObj", "ObjFlags",
          "Denotation", "UploadFile", "DownloadFile", "Count"});
}

void Interpreter::compact(const RawSection& s, const Object& o, const Entry& proto) {
  Entry s0;
  s0.index = o.index;
  s0.line = s.line;
  s0.parameter_name = "Number of entries";
  s0.data_type = 0x0005;
  s0.access = EdsAccess::kRo;
  s0.default_value = o.sub_number;
  e_.entries[static_cast<std::uint32_t>(o.index) << 8] = s0;
  for (unsigned sub = 1; sub <= o.sub_number; ++sub) {
    Entry en = proto;
    en.sub = static_cast<std::uint8_t>(sub);
    en.object_type = 7;
    e_.entries[(static_cast<std::uint32_t>(o.index) << 8) | sub] = en;
  }
}

void Interpreter::object_section(const RawSection& s, std::uint16_t index, int sub) {
  Entry en;
  en.index = index;
  en.sub = static_cast<std::uint8_t>(sub < 0 ? 0 : sub);
  en.line = s.line;
  entry_keys(s, en);
  const bool header = sub < 0 && (en.object_type == 8 || en.object_type == 9);
  if (!header) {
    if (en.access == EdsAccess::kAbsent && s.get("AccessType") == nullptr)
      warn(s, nullptr, "no AccessType");
    if (en.data_type == 0 && s.get("DataType") == nullptr) warn(s, nullptr, "no DataType");
    if (sub >= 0 && !e_.objects.count(index))
      warn(s, nullptr,
           "sub-index section without an ARRAY/RECORD object [" + s.name.substr(0, 4) + "]");
    e_.entries[(static_cast<std::uint32_t>(index) << 8) | en.sub] = en;
    return;
  }
  Object o;
  o.index = index;
  o.line = s.line;
  o.parameter_name = en.parameter_name;
  o.object_type = en.object_type;
  unsigned_key(s, "SubNumber", o.sub_number, 255);
  std::uint8_t n_compact = 0;
  unsigned_key(s, "CompactSubObj", n_compact, 254);
  if (n_compact != 0) {
    o.compact = true;
    o.sub_number = n_compact;
    compact(s, o, en);
  }
  e_.objects[index] = o;
}

void Interpreter::check_objects() {
  for (const auto& [index, o] : e_.objects) {
    if (o.compact) continue;
    unsigned subs = 0;
    for (auto it = e_.entries.lower_bound(static_cast<std::uint32_t>(index) << 8);
         it != e_.entries.end() && (it->first >> 8) == index; ++it)
      ++subs;
    if (subs != o.sub_number)
      e_.warnings.push_back({o.line, to_hex4(index), "SubNumber",
                             "SubNumber=" + std::to_string(o.sub_number) + " but " +
                                 std::to_string(subs) + " sub-index sections"});
  }
  std::set<std::uint16_t> listed;
  for (const auto* l : {&e_.mandatory, &e_.optional, &e_.manufacturer})
    for (std::uint16_t i : *l) {
      listed.insert(i);
      if (!e_.has_index(i))
        e_.warnings.push_back(
            {0, "", "", "object 0x" + to_hex4(i) + " is listed but has no section"});
    }
  std::map<std::uint16_t, int> present;  // index -> line
  for (const auto& [index, o] : e_.objects) present.emplace(index, o.line);
  for (const auto& [key, en] : e_.entries) present.emplace(en.index, en.line);
  for (const auto& [index, line] : present)
    if (!listed.count(index))
      e_.warnings.push_back({line, to_hex4(index), "",
                             "object not in [MandatoryObjects], [OptionalObjects] or "
                             "[ManufacturerObjects]"});
}

}  // namespace tissueq::firmware_if::eds
