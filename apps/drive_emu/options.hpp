#pragma once
// Command-line parsing for tissueq-drive-emu: node lists and --fault specs.
// Bad values throw tissueq::cli::UsageError naming the option and the value.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "../tissueq/commands.hpp"  // tissueq::cli::UsageError
#include "tissueq/firmware_if/drive.hpp"

namespace tissueq::drive_emu {

// "1-4", "1,3,5", "2" -> sorted node ids in 1..127; a node given twice
// ("1,1", "1-3,2") is a UsageError.
std::vector<std::uint8_t> parse_nodes(const std::string& text);

// One --fault spec applied to the plan of `node`:
//   heartbeat-stop:N[:SYNCS]    node N stops producing heartbeats once SYNCS SYNCs
//                               (default 0: from power-on) passed in operation enabled
//   emcy:N:CODE[:SYNCS]         after SYNCS (default 0) SYNCs in operation enabled,
//                               send EMCY CODE (hex, e.g. 0x5530) and enter fault
//   sdo-abort:N[:INDEX[:CODE]]  abort SDOs to INDEX (hex, default all) with CODE
//                               (hex, default 0x08000000)
//   drop-tpdo:N:K[:SYNCS]       drop every K-th TPDO (1 = all), once SYNCS SYNCs
//                               (default 0) passed in operation enabled
//   fault-at-start:N:CODE       power on in fault with EMCY CODE; no reset clears it
//   delay-tpdo:N:US             send each TPDO US microseconds late
//   malformed:N                 TPDO1 cut to 3 bytes, heartbeats 2 bytes long
void apply_fault(const std::string& spec, std::map<std::uint8_t, firmware_if::FaultPlan>& plans);

// One --profile spec applied to the personalities of the nodes in `profiles`
// (every node of --nodes is a key; default full):
//   NAME                  every node gets personality NAME
//   N:NAME[,N:NAME...]    node N gets NAME (e.g. 1:minimal,2:strict-remap)
// NAME is one of firmware_if::to_string(Personality): full, minimal,
// fixed-mapping, strict-remap, boots-in-fault, no-csp, heartbeat-at-boot,
// write-only-mode, ms-period. Specs apply in order (later ones win).
void apply_profile(const std::string& spec,
                   std::map<std::uint8_t, firmware_if::Personality>& profiles);
// "full, minimal, ..." (for help and error texts).
std::string personality_names();

}  // namespace tissueq::drive_emu
