#include "can_scan_output.hpp"

#include "tissueq/firmware_if/sdo.hpp"

#include <cstdio>
#include <string_view>
#include <vector>

namespace tissueq::cli {

namespace {

using hal_can::NodeReport;
using hal_can::ObjectRead;
using hal_can::ReadStatus;

struct Named {
  std::uint16_t index;
  std::uint8_t sub;
  const char* name;
};
constexpr Named kNamed[] = {{0x1000, 0, "device type"},
                            {0x1018, 0, "identity entries"},
                            {0x1018, 1, "vendor-ID"},
                            {0x1018, 2, "product code"},
                            {0x1018, 3, "revision number"},
                            {0x1018, 4, "serial number"},
                            {0x1008, 0, "device name"},
                            {0x6502, 0, "supported drive modes"},
                            {0x6060, 0, "modes of operation"},
                            {0x6061, 0, "modes display"},
                            {0x6041, 0, "statusword"},
                            {0x1017, 0, "producer heartbeat ms"},
                            {0x1016, 0, "consumer entries"},
                            {0x1016, 1, "consumer heartbeat 1"},
                            {0x60C2, 1, "interpolation period"},
                            {0x60C2, 2, "interpolation index"}};

std::string hex(std::uint32_t v, int digits = 8) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, v);
  return b;
}

const char* nmt_name(firmware_if::NmtState s) {
  switch (s) {
    case firmware_if::NmtState::kBootUp:
      return "boot-up";
    case firmware_if::NmtState::kStopped:
      return "stopped";
    case firmware_if::NmtState::kOperational:
      return "operational";
    case firmware_if::NmtState::kPreOperational:
      return "pre-operational";
  }
  return "?";
}

bool is_int8(std::uint16_t index, std::uint8_t sub) {
  return index == 0x6060 || index == 0x6061 || (index == 0x60C2 && sub == 2);
}

// "0x00020192", "abort 0x06020000 (object does not exist ...)", "no answer".
std::string cell(const NodeReport& r, const ObjectRead* o) {
  if (o == nullptr) return "-";
  switch (o->status) {
    case ReadStatus::kOk:
      if (o->index == 0x1008) return "\"" + std::string(r.device_name) + "\"";
      if (is_int8(o->index, o->sub))  // INTEGER8: modes, interpolation time index
        return std::to_string(static_cast<std::int8_t>(o->value)) + " (" + hex(o->value, 2) + ")";
      if (o->index == 0x6041) return hex(o->value, 4);  // statusword: bits
      if (o->size == 1 || o->size == 2)
        return std::to_string(o->value) + " (" + hex(o->value, 2 * o->size) + ")";
      return hex(o->value);
    case ReadStatus::kAborted:
      return "abort " + hex(o->abort_code) + " (" + firmware_if::abort_text(o->abort_code) + ")";
    case ReadStatus::kTimedOut:
      return "no answer";
    case ReadStatus::kProtocolError:
      return "protocol error";
    default:
      return "-";
  }
}

std::string pdo_row(const NodeReport& r, bool rpdo, int n) {
  const auto comm = static_cast<std::uint16_t>((rpdo ? 0x1400 : 0x1800) + n - 1);
  const auto map = static_cast<std::uint16_t>(comm + 0x200);
  auto short_cell = [&](std::uint16_t i, std::uint8_t s) {
    const ObjectRead* o = r.find(i, s);
    if (o == nullptr) return std::string("-");
    if (o->status == ReadStatus::kOk) return s == 1 ? hex(o->value) : std::to_string(o->value);
    return o->status == ReadStatus::kAborted ? "abort " + hex(o->abort_code) : cell(r, o);
  };
  std::string mapping;
  std::uint32_t count = 0;
  if (r.value(map, 0, count)) {
    for (std::uint8_t s = 1; s <= count && s <= 8; ++s) {
      std::uint32_t e = 0;
      char b[24];
      if (r.value(map, s, e))
        std::snprintf(b, sizeof b, "%04X:%X/%u ", e >> 16, (e >> 8) & 0xFF, e & 0xFF);
      else
        std::snprintf(b, sizeof b, "?(%u) ", s);
      mapping += b;
    }
    if (count == 0) mapping = "(empty)";
    if (!mapping.empty() && mapping.back() == ' ') mapping.pop_back();
  } else {
    mapping = short_cell(map, 0);
  }
  char line[256];
  std::snprintf(line, sizeof line, "  %s%d  %-12s %-15s %-15s %s\n", rpdo ? "RPDO" : "TPDO", n,
                short_cell(comm, 1).c_str(), short_cell(comm, 2).c_str(),
                short_cell(comm, 5).c_str(), mapping.c_str());
  return line;
}

nlohmann::json read_json(const NodeReport& r, const ObjectRead& o) {
  nlohmann::json j = {{"index", hex(o.index, 4)}, {"sub", o.sub}, {"status", to_string(o.status)}};
  if (o.status == ReadStatus::kOk) {
    j["value"] = hex(o.value);
    j["size"] = o.size;
    if (o.index == 0x1008) j["text"] = r.device_name;
  } else if (o.status == ReadStatus::kAborted || o.status == ReadStatus::kTimedOut) {
    j["abort_code"] = hex(o.abort_code);
    j["abort_text"] = firmware_if::abort_text(o.abort_code);
  }
  return j;
}

nlohmann::json node_json(const NodeReport& r) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < r.read_count; ++i) objects.push_back(read_json(r, r.reads[i]));
  nlohmann::json j = {{"node", r.node},
                      {"heard_bootup", r.heard_bootup},
                      {"heard_heartbeat", r.heard_heartbeat},
                      {"nmt_state", nmt_name(r.last_state)},
                      {"heartbeat_interval_ms", r.heartbeat_interval_us / 1000.0},
                      {"answered_sdo", r.answered_sdo},
                      {"gave_up", r.gave_up},
                      {"emcy_count", r.emcies},
                      {"last_emcy", hex(r.last_emcy, 4)},
                      {"objects", objects}};
  std::uint32_t dummy = 0;
  j["device_name"] = r.value(0x1008, 0, dummy) ? nlohmann::json(r.device_name) : nlohmann::json();
  j["device_name_truncated"] = r.device_name_truncated;
  if (!r.heard_heartbeat) j["heartbeat_interval_ms"] = nullptr;
  return j;
}

std::vector<std::string> split_notes(const char* notes) {
  std::vector<std::string> out;
  std::string_view s(notes);
  while (!s.empty()) {
    const std::size_t k = s.find("; ");
    out.emplace_back(s.substr(0, k));
    if (k == std::string_view::npos) break;
    s.remove_prefix(k + 2);
  }
  return out;
}

}  // namespace

std::string scan_table(const NodeReport& r) {
  std::string t = "node " + std::to_string(r.node) + ": ";
  t += r.heard_bootup ? "boot-up heard" : (r.heard_heartbeat ? "heartbeat heard" : "found by SDO");
  if (r.heard_heartbeat)
    t += ", heartbeat every " + std::to_string(r.heartbeat_interval_us / 1000) + " ms";
  t += ", NMT " + std::string(nmt_name(r.last_state));
  if (r.emcies != 0)
    t += ", " + std::to_string(r.emcies) + " EMCY (last " + hex(r.last_emcy, 4) + ")";
  if (r.gave_up) t += ", STOPPED ANSWERING";
  t += "\n";
  for (const Named& n : kNamed) {
    char line[320];
    std::snprintf(line, sizeof line, "  0x%04X:%u  %-22s %s\n", n.index, n.sub, n.name,
                  cell(r, r.find(n.index, n.sub)).c_str());
    t += line;
  }
  t += "  PDO    COB-ID (:1)  type (:2)       event (:5)      mapping (index:sub/bits)\n";
  for (bool rpdo : {true, false})
    for (int n = 1; n <= 4; ++n) t += pdo_row(r, rpdo, n);
  return t;
}

std::string verdict_text(const hal_can::ScanVerdict& v, const std::string& config) {
  std::string t =
      "with " + config + ": tissueq run " + (v.will_start ? "will start" : "will NOT start") + "\n";
  for (std::size_t i = 0; i < v.count; ++i) {
    const hal_can::NodeVerdict& n = v.nodes[i];
    if (n.reason[0] != '\0')
      t += std::string("  ") + n.reason + "\n";
    else if (n.axis >= 0)
      t += "  node " + std::to_string(n.node) + " (arm.axes[" + std::to_string(n.axis) +
           "]): will start\n";
    else
      t += "  node " + std::to_string(n.node) + ": not in the config\n";
    if (n.eds[0] != '\0') t += std::string("      plan from EDS ") + n.eds + "\n";
    for (const std::string& s : split_notes(n.notes))
      if (n.axis >= 0) t += "      " + s + "\n";
  }
  return t;
}

nlohmann::json scan_json(const hal_can::BusScanner& s, const std::string& iface,
                         const hal_can::ScanVerdict* v, const std::string& config) {
  nlohmann::json nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < s.found(); ++i) nodes.push_back(node_json(s.report(i)));
  std::vector<int> probed;
  for (int n = 1; n <= 127; ++n)
    if (s.options().nodes[static_cast<std::size_t>(n)]) probed.push_back(n);
  nlohmann::json j = {{"iface", iface},
                      {"nodes_probed", probed},
                      {"listen_ms", s.options().listen_us / 1000},
                      {"probe_timeout_ms", s.options().probe_timeout_us / 1000},
                      {"sdo_timeout_ms", s.options().sdo_timeout_us / 1000},
                      {"found", s.found()},
                      {"silent", s.silent()},
                      {"nodes", nodes}};
  if (v != nullptr) {
    nlohmann::json vs = nlohmann::json::array();
    for (std::size_t i = 0; i < v->count; ++i) {
      const hal_can::NodeVerdict& n = v->nodes[i];
      vs.push_back({{"node", n.node},
                    {"axis", n.axis >= 0 ? nlohmann::json(n.axis) : nlohmann::json()},
                    {"will_start", n.will_start},
                    {"eds", n.eds[0] != '\0' ? nlohmann::json(n.eds) : nlohmann::json()},
                    {"reason", n.reason},
                    {"notes", split_notes(n.notes)}});
    }
    j["verdict"] = {{"config", config}, {"will_start", v->will_start}, {"nodes", vs}};
  }
  return j;
}

}  // namespace tissueq::cli
