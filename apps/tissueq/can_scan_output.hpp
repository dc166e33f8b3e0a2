#pragma once
// `tissueq can scan` output: the human table per node (stdout) and the JSON
// document (--json), from a finished hal_can::BusScanner and, with --config,
// its hal_can::ScanVerdict. Not real-time (strings, nlohmann-json).
#include <nlohmann/json.hpp>
#include <string>

#include "tissueq/hal_can/bus_scanner.hpp"
#include "tissueq/hal_can/scan_verdict.hpp"

namespace tissueq::cli {

// The table of one node: the objects read, then its PDOs.
std::string scan_table(const hal_can::NodeReport& r);
// One line per verdict entry, then its notes indented.
std::string verdict_text(const hal_can::ScanVerdict& v, const std::string& config);

// The whole scan as JSON; `verdict` may be null (no --config).
nlohmann::json scan_json(const hal_can::BusScanner& s, const std::string& iface,
                         const hal_can::ScanVerdict* verdict, const std::string& config);

}  // namespace tissueq::cli
