#pragma once
// The one error of the bring-up layer's file loaders (scene files, run
// configurations): one line "file:line: field: what", line 1-based, 0 when
// the field is missing from the whole file or the input was built in code, e.g.
//   scenes/c1.yaml:12: graspers[1].node: (30, 12) is outside the 25 x 25 grid
//   configs/robot-vcan.yaml:14: arm.axes[2].sign: expected -1..1, got 2
// Not real-time: loading allocates and throws; nothing here runs in a cycle.
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

namespace tissueq::system {

// `text` with every control byte written as an escape (\n, \r, \t, \xNN): a
// key or a yaml-cpp message quoting the input may hold a newline or a NUL,
// and an error must stay one line (found by fuzz_scene / fuzz_run_config).
inline std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", u);
      out += hex;
    }
  }
  return out;
}

struct ConfigError : std::runtime_error {
  explicit ConfigError(const std::string& what) : std::runtime_error(one_line(what)) {}
};

// Field path ("graspers[1].node") -> 1-based line, filled while parsing so
// that checks made after parsing can name the line too.
using FieldLines = std::map<std::string, int>;

// Throws ConfigError "source:line: field: what" with the line of `field` in
// `lines`, else of its nearest parent there ("a.b[2].c", "a.b[2]", "a.b",
// "a"), else 0.
[[noreturn]] void fail_at_field(const std::string& source, const FieldLines& lines,
                                const std::string& field, const std::string& what);

}  // namespace tissueq::system
