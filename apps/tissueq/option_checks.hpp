#pragma once
// Strict option values for both programs (tissueq, tissueq-drive-emu): CLI11
// validators that read the option's text before CLI11 converts it, so that a
// value it would wrap (`--seed -1` -> 2^64 - 1), saturate or take as NaN or a
// silent default is a usage error naming the option (exit 2):
//   tissueq: --seed: '-1' is not an integer in 0..9223372036854775807 (see --help)
// (CLI::Range and CLI::PositiveNumber let NaN through.) Not real-time.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>

namespace tissueq::cli {

// A decimal integer in [lo, hi]: digits with an optional '-', nothing else.
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi);
// Seeds are 0 .. 2^63 - 1 (what a JSON reader keeps exactly as signed).
inline CLI::Validator seed_value() {
  return integer_in(0, std::numeric_limits<std::int64_t>::max());
}
// A finite decimal number in (lo|[lo, hi)|hi] ("inf" and "nan" are refused).
CLI::Validator number_in(double lo, double hi, bool lo_open = true, bool hi_open = false);
// Exactly "0" or "1" (a 0/1 switch).
CLI::Validator zero_or_one();

// The exit code and stderr line of a CLI11 parse error: help and version as
// CLI11 prints them (0); anything else "<program>: <what> (see --help)", 2.
int parse_error_exit(const CLI::App& app, const CLI::ParseError& e, const char* program);

}  // namespace tissueq::cli
