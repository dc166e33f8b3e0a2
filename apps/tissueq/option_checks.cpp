// Strict option values (option_checks.hpp).
#include "option_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace tissueq::cli {

namespace {

std::string in_quotes(const std::string& s) {
  std::string q = "'";
  q += s;
  q += "'";
  return q;
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        std::int64_t v = 0;
        const char* end = s.data() + s.size();
        const auto [p, ec] = std::from_chars(s.data(), end, v);
        if (s.empty() || ec != std::errc() || p != end || v < lo || v > hi)
          return in_quotes(s) + " is not an integer in " + range;
        return {};
      },
      "INT in " + range, "integer_in");
}

CLI::Validator number_in(double lo, double hi, bool lo_open, bool hi_open) {
  const std::string range = (lo_open ? "(" : "[") + g(lo) + ", " + g(hi) + (hi_open ? ")" : "]");
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        double v = 0;
        const char* end = s.data() + s.size();
        const auto [p, ec] = std::from_chars(s.data(), end, v);
        const bool in = ec == std::errc() && p == end && std::isfinite(v) &&
                        (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        if (s.empty() || !in) return in_quotes(s) + " is not a finite number in " + range;
        return {};
      },
      "NUMBER in " + range, "number_in");
}

CLI::Validator zero_or_one() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        return s == "0" || s == "1" ? std::string() : in_quotes(s) + " is not 0 or 1";
      },
      "0|1", "zero_or_one");
}

int parse_error_exit(const CLI::App& app, const CLI::ParseError& e, const char* program) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  std::fprintf(stderr, "%s: %s (see --help)\n", program, e.what());
  return 2;
}

}  // namespace tissueq::cli
