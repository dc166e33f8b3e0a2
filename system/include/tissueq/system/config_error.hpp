#pragma once
// The one error of the bring-up layer's file loaders (scene files, run
// configurations): one line "file:line: field: what", line 1-based, 0 when
// the field is missing from the whole file or the input was built in code, e.g.
//   scenes/c1.yaml:12: graspers[1].node: (30, 12) is outside the 25 x 25 grid
//   configs/robot-vcan.yaml:14: arm.axes[2].sign: expected -1..1, got 2
// Not real-time: loading allocates and throws; nothing here runs in a cycle.
#include <map>
#include <stdexcept>
#include <string>

namespace tissueq::system {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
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
