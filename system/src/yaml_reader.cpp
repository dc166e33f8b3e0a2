// The YAML field reader (yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <charconv>
#include <cmath>

#include "tissueq/rt/bounded_read.hpp"

namespace tissueq::system::detail {

YamlReader::YamlReader(std::string source, FieldLines* lines)
    : source_(std::move(source)),
      base_(std::filesystem::path(source_).parent_path()),
      lines_(lines) {}

void YamlReader::fail(const YAML::Node& at, const std::string& field,
                      const std::string& what) const {
  const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
  throw ConfigError(source_ + ":" + std::to_string(line) + ": " + field + ": " + what);
}

YAML::Node YamlReader::child(const YAML::Node& parent, const char* key, const std::string& field,
                             bool required) const {
  if (!parent.IsMap()) fail(parent, field, "expected a mapping");
  YAML::Node n = parent[key];
  if (!n.IsDefined() || n.IsNull()) {
    if (required) fail(parent, field, "missing");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  record(field, n);
  return n;
}

void YamlReader::record(const std::string& field, const YAML::Node& n) const {
  if (lines_ != nullptr) (*lines_)[field] = n.Mark().line + 1;
}

void YamlReader::only_keys(const YAML::Node& map, const std::string& field,
                           std::initializer_list<const char*> keys) const {
  if (!map.IsMap()) fail(map, field.empty() ? "(top level)" : field, "expected a mapping");
  for (const auto& kv : map) {
    const auto name = kv.first.as<std::string>();
    bool known = false;
    for (const char* k : keys) known = known || name == k;
    if (!known) fail(kv.first, field.empty() ? name : field + "." + name, "unknown field");
  }
}

double YamlReader::number(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar()) fail(n, field, "expected a number");
  double v = 0;
  if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

std::int64_t YamlReader::integer(const YAML::Node& n, const std::string& field, std::int64_t lo,
                                 std::int64_t hi) const {
  auto range = [&] {
    fail(n, field,
         "expected " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + n.Scalar());
  };
  // Plain decimals exactly (a double would round 2^63 - 1); others as numbers.
  if (n.IsScalar()) {
    const std::string& t = n.Scalar();
    std::int64_t x = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (!t.empty() && p == t.data() + t.size()) {
      if (ec != std::errc() || x < lo || x > hi) range();
      return x;
    }
  }
  const double v = number(n, field);
  if (v != std::floor(v)) fail(n, field, "expected an integer, got '" + n.Scalar() + "'");
  // 2^63 as a double is above every int64: compare below it.
  if (v < static_cast<double>(lo) || v >= 9223372036854775808.0 || v > static_cast<double>(hi))
    range();
  return static_cast<std::int64_t>(v);
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& field) const {
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
    fail(n, field, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : "") + "'");
  return b;
}

std::string YamlReader::text(const YAML::Node& n, const std::string& field) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, field, "expected a non-empty string");
  return n.Scalar();
}

std::string YamlReader::path(const YAML::Node& n, const std::string& field) const {
  const std::filesystem::path p(text(n, field));
  return (p.is_absolute() || base_.empty() ? p : base_ / p).lexically_normal().string();
}

void YamlReader::list_of(const YAML::Node& n, const std::string& field, std::size_t size,
                         const char* what) const {
  if (!n.IsSequence() || n.size() != size)
    fail(n, field, "expected a list of " + std::to_string(size) + " " + what);
}

std::string read_text_file(const std::string& path) {
  std::string text;
  const std::string error = rt::read_file_bounded(path, text);
  if (!error.empty()) throw ConfigError(path + ":0: (file): " + error);
  return text;
}

}  // namespace tissueq::system::detail
