// The Eds model's queries and its digest for the master (DriveFacts).
#include <string>

#include "tissueq/firmware_if/eds.hpp"

namespace tissueq::firmware_if::eds {

namespace {
std::uint32_t key_of(std::uint16_t index, std::uint8_t sub) {
  return (static_cast<std::uint32_t>(index) << 8) | sub;
}

ObjectFact fact_of(const Entry& en) {
  ObjectFact f;
  f.index = en.index;
  f.sub = en.sub;
  // An entry without a valid AccessType exists all the same: treat it as ro,
  // the most careful reading (the parser warned about it).
  f.access = en.access == EdsAccess::kAbsent ? EdsAccess::kRo : en.access;
  f.pdo_mappable = en.pdo_mapping;
  f.data_type = en.data_type;
  const std::optional<std::int64_t> v = en.parameter_value ? en.parameter_value : en.default_value;
  if (v) {
    f.has_value = true;
    f.value = static_cast<std::uint32_t>(static_cast<std::uint64_t>(*v));
    f.node_relative = en.node_relative;
  }
  return f;
}
}  // namespace

const Entry* Eds::find(std::uint16_t index, std::uint8_t sub) const {
  const auto it = entries.find(key_of(index, sub));
  return it == entries.end() ? nullptr : &it->second;
}

bool Eds::has_index(std::uint16_t index) const {
  if (objects.count(index) != 0) return true;
  const auto it = entries.lower_bound(key_of(index, 0));
  return it != entries.end() && (it->first >> 8) == index;
}

std::optional<std::int64_t> Eds::value(std::uint16_t index, std::uint8_t sub) const {
  const Entry* en = find(index, sub);
  if (en == nullptr) return std::nullopt;
  return en->parameter_value ? en->parameter_value : en->default_value;
}

WriteCheck Eds::check_write(std::uint16_t index, std::uint8_t sub, std::uint8_t size_bytes) const {
  const Entry* en = find(index, sub);
  return firmware_if::check_write(en != nullptr ? fact_of(*en) : ObjectFact{}, index, sub,
                                  size_bytes);
}

DriveFacts make_drive_facts(const Eds& e) {
  DriveFacts f;
  init_watch_list(f);
  for (ObjectFact& o : f.objects) {
    if (const Entry* en = e.find(o.index, o.sub)) o = fact_of(*en);
  }
  f.loaded = true;
  const DeviceInfo& d = e.device_info;
  f.has_vendor_number = d.vendor_number.has_value();
  f.has_product_number = d.product_number.has_value();
  f.has_revision_number = d.revision_number.has_value();
  f.vendor_number = d.vendor_number.value_or(0);
  f.product_number = d.product_number.value_or(0);
  f.revision_number = d.revision_number.value_or(0);
  f.granularity = d.granularity;
  f.nr_rxpdo = static_cast<std::uint8_t>(d.nr_of_rxpdo > 255 ? 255 : d.nr_of_rxpdo);
  f.nr_txpdo = static_cast<std::uint8_t>(d.nr_of_txpdo > 255 ? 255 : d.nr_of_txpdo);
  f.simple_boot_up_slave = d.simple_boot_up_slave;
  f.node_id = e.dcf ? e.node_id : 0;
  f.warnings = static_cast<std::uint16_t>(e.warnings.size() > 65535 ? 65535 : e.warnings.size());
  return f;
}

std::string format_warning(const Eds& e, const Warning& w) {
  std::string s = e.source;
  if (w.line > 0) s.append(":").append(std::to_string(w.line));
  s.append(":");
  if (!w.section.empty()) s.append(" [").append(w.section).append("]");
  if (!w.key.empty()) s.append(" ").append(w.key);
  if (!w.section.empty() || !w.key.empty()) s.append(":");
  s.append(" ").append(w.text);
  return s;
}

}  // namespace tissueq::firmware_if::eds
