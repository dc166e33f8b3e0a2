#pragma once
// Checks shared by the interop matrix tests (test_hil_interop): a run that
// ends on SIGTERM after a ramp, a fail-safe stop on an injected fault, a
// start-up refused with its line.
#include <cstdint>
#include <string>

#include "interop_run.hpp"

namespace tissueq::hil::interop {

extern std::string g_policy;

// Start-up, enable, a CSP ramp the positions follow, SIGTERM: exit 0, every
// drive acknowledged the shutdown (its heartbeat says pre-operational after
// the quick stop). The figures printed.
void expect_ramp_and_sigterm(const RunSpec& spec, const Outcome& o);
// A fail-safe stop: `exit_code`, `reason` and `node` in summary.json and on
// stderr, a quick stop to every drive within `bound_ms` of `evidence_us` (and
// not before `not_before_ms`). The figures printed with `what`.
void expect_fault_stop(const RunSpec& spec, const Outcome& o, const char* reason, int node,
                       int exit_code, std::uint64_t evidence_us, double not_before_ms,
                       double bound_ms, const char* what);
// The time of the last frame of `id` before `until_us` (0: any time); 0 if none.
std::uint64_t last_frame(const Outcome& o, std::uint32_t id, std::uint64_t until_us = 0);
// "[matrix] NAME ok|FAILED exit=N" (report()), after a test's checks.
void report_result(const RunSpec& spec, const Outcome& o);
// A refused start-up: exit 1, no drive ever commanded enable operation, and
// some line of the output matches `line_regex` (ECMAScript) whole.
void expect_refused(const Outcome& o, const std::string& line_regex);

}  // namespace tissueq::hil::interop
