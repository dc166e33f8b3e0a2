#include "options.hpp"

#include <algorithm>
#include <sstream>

#include "../tissueq/commands.hpp"

namespace tissueq::drive_emu {
namespace {

using cli::UsageError;

unsigned long number(const std::string& s, const std::string& what, unsigned long max) {
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(s, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || v > max) {
    throw UsageError(what + ": '" + s + "' is not a number in 0.." + std::to_string(max));
  }
  return v;
}

std::uint8_t node_id(const std::string& s, const std::string& what) {
  const unsigned long v = number(s, what, 127);
  if (v == 0) throw UsageError(what + ": node id must be 1..127");
  return static_cast<std::uint8_t>(v);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

}  // namespace

std::vector<std::uint8_t> parse_nodes(const std::string& text) {
  std::vector<std::uint8_t> nodes;
  for (const std::string& part : split(text, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      nodes.push_back(node_id(part, "--nodes"));
      continue;
    }
    const std::uint8_t a = node_id(part.substr(0, dash), "--nodes");
    const std::uint8_t b = node_id(part.substr(dash + 1), "--nodes");
    if (b < a) throw UsageError("--nodes: range '" + part + "' runs backwards");
    for (int n = a; n <= b; ++n) nodes.push_back(static_cast<std::uint8_t>(n));
  }
  std::sort(nodes.begin(), nodes.end());
  // A node given twice is a typo (two drives cannot share an id): refused.
  if (const auto d = std::adjacent_find(nodes.begin(), nodes.end()); d != nodes.end())
    throw UsageError("--nodes: node " + std::to_string(*d) + " given twice in '" + text + "'");
  if (nodes.empty()) throw UsageError("--nodes: no node given");
  return nodes;
}

void apply_fault(const std::string& spec, std::map<std::uint8_t, firmware_if::FaultPlan>& plans) {
  const std::vector<std::string> f = split(spec, ':');
  const std::string what = "--fault " + spec;
  if (f.size() < 2) throw UsageError(what + ": expected KIND:NODE[:...]");
  const std::uint8_t node = node_id(f[1], what);
  if (plans.find(node) == plans.end()) throw UsageError(what + ": node is not in --nodes");
  firmware_if::FaultPlan& p = plans[node];
  const std::string& kind = f[0];
  auto need = [&](std::size_t lo, std::size_t hi) {
    if (f.size() < lo || f.size() > hi) throw UsageError(what + ": wrong number of fields");
  };
  if (kind == "heartbeat-stop") {
    need(2, 3);
    p.stop_heartbeat = true;
    p.stop_heartbeat_after_syncs =
        f.size() > 2 ? static_cast<std::uint32_t>(number(f[2], what, 1000000)) : 0;
  } else if (kind == "emcy") {
    need(3, 4);
    p.emcy_code = static_cast<std::uint16_t>(number(f[2], what, 0xFFFF));
    if (p.emcy_code == 0) throw UsageError(what + ": EMCY code 0 means 'no error'");
    p.emcy_after_syncs = f.size() > 3 ? static_cast<std::uint32_t>(number(f[3], what, 1000000)) : 0;
  } else if (kind == "sdo-abort") {
    need(2, 4);
    p.abort_sdo = true;
    p.abort_index = f.size() > 2 ? static_cast<std::uint16_t>(number(f[2], what, 0xFFFF)) : 0;
    if (f.size() > 3) p.abort_code = static_cast<std::uint32_t>(number(f[3], what, 0xFFFFFFFF));
  } else if (kind == "drop-tpdo") {
    need(3, 4);
    p.drop_tpdo_every = static_cast<std::uint32_t>(number(f[2], what, 1000000));
    if (p.drop_tpdo_every == 0) throw UsageError(what + ": K must be >= 1");
    p.drop_tpdo_after_syncs =
        f.size() > 3 ? static_cast<std::uint32_t>(number(f[3], what, 1000000)) : 0;
  } else if (kind == "fault-at-start") {
    need(3, 3);
    p.fault_at_start = static_cast<std::uint16_t>(number(f[2], what, 0xFFFF));
    if (p.fault_at_start == 0) throw UsageError(what + ": EMCY code 0 means 'no error'");
  } else if (kind == "delay-tpdo") {
    need(3, 3);
    p.delay_tpdo_us = static_cast<std::uint32_t>(number(f[2], what, 10000000));
  } else if (kind == "malformed") {
    need(2, 2);
    p.malformed = true;
  } else {
    throw UsageError(what + ": unknown fault kind '" + kind +
                     "' (heartbeat-stop, emcy, sdo-abort, drop-tpdo, delay-tpdo, malformed, "
                     "fault-at-start)");
  }
}

std::string personality_names() {
  std::string s;
  for (int i = 0; i < static_cast<int>(firmware_if::Personality::kCount); ++i) {
    if (i != 0) s += ", ";
    s += firmware_if::to_string(static_cast<firmware_if::Personality>(i));
  }
  return s;
}

void apply_profile(const std::string& spec,
                   std::map<std::uint8_t, firmware_if::Personality>& profiles) {
  const std::string what = "--profile " + spec;
  auto personality = [&](const std::string& name) {
    firmware_if::Personality p{};
    if (!firmware_if::parse_personality(name.c_str(), p))
      throw UsageError(what + ": unknown personality '" + name + "' (" + personality_names() + ")");
    return p;
  };
  if (spec.find(':') == std::string::npos) {
    const firmware_if::Personality p = personality(spec);
    for (auto& [node, q] : profiles) q = p;
    return;
  }
  for (const std::string& part : split(spec, ',')) {
    const auto colon = part.find(':');
    if (colon == std::string::npos)
      throw UsageError(what + ": expected N:NAME, got '" + part + "'");
    const std::uint8_t node = node_id(part.substr(0, colon), what);
    if (profiles.find(node) == profiles.end()) throw UsageError(what + ": node is not in --nodes");
    profiles[node] = personality(part.substr(colon + 1));
  }
}

}  // namespace tissueq::drive_emu
