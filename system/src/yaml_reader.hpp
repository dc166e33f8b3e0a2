#pragma once
// The bring-up layer's one YAML field reader (private to tissueq::system):
// the scene loader and the run-config loader read every field through it, so
// both give the same errors, "file:line: field: what" (config_error.hpp).
// Not real-time (yaml-cpp allocates and throws).
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "tissueq/sim/scene.hpp"
#include "tissueq/system/config_error.hpp"

namespace tissueq::system::detail {

class YamlReader {
 public:
  // `source` names the input in errors; its folder resolves relative paths.
  // With `lines`, every field child() finds records its line there.
  explicit YamlReader(std::string source, FieldLines* lines = nullptr);

  const std::string& source() const noexcept { return source_; }

  // Throws ConfigError "source:line: field: what" (line of `at`; 0 when undefined).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const;

  // The child `key` of mapping `parent` (path `field`); a missing or null
  // required child is "field: missing" at the parent's line, an optional
  // one an undefined node.
  YAML::Node child(const YAML::Node& parent, const char* key, const std::string& field,
                   bool required) const;
  // `map` is a mapping whose keys are all in `keys` ("unknown field" otherwise).
  void only_keys(const YAML::Node& map, const std::string& field,
                 std::initializer_list<const char*> keys) const;

  double number(const YAML::Node& n, const std::string& field) const;
  // An integer in [lo, hi].
  std::int64_t integer(const YAML::Node& n, const std::string& field, std::int64_t lo,
                       std::int64_t hi) const;
  bool boolean(const YAML::Node& n, const std::string& field) const;
  // A non-empty string.
  std::string text(const YAML::Node& n, const std::string& field) const;
  // A path, relative ones taken from the source's folder.
  std::string path(const YAML::Node& n, const std::string& field) const;

  template <std::size_t N>
  std::array<double, N> numbers(const YAML::Node& n, const std::string& field) const {
    list_of(n, field, N, "numbers");
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = number(n[i], indexed(field, i));
    return a;
  }
  template <std::size_t N>
  std::array<int, N> integers(const YAML::Node& n, const std::string& field, std::int64_t lo,
                              std::int64_t hi) const {
    list_of(n, field, N, "integers");
    std::array<int, N> a{};
    for (std::size_t i = 0; i < N; ++i)
      a[i] = static_cast<int>(integer(n[i], indexed(field, i), lo, hi));
    return a;
  }

  // A required number; an optional one (`def` when absent).
  double number_at(const YAML::Node& parent, const char* key, const std::string& field) const {
    return number(child(parent, key, field, true), field);
  }
  double number_or(const YAML::Node& parent, const char* key, const std::string& field,
                   double def) const {
    const YAML::Node n = child(parent, key, field, false);
    return n.IsDefined() ? number(n, field) : def;
  }
  // Calls set(node, field) when the optional child `key` is there.
  template <typename F>
  void with(const YAML::Node& parent, const char* key, const std::string& field, F&& set) const {
    const YAML::Node n = child(parent, key, field, false);
    if (n.IsDefined()) std::forward<F>(set)(n, field);
  }

  // Records the line of `n` for `field` (list items, which child() does not see).
  void record(const std::string& field, const YAML::Node& n) const;

  static std::string indexed(const std::string& field, std::size_t i) {
    return field + "[" + std::to_string(i) + "]";
  }

 private:
  void list_of(const YAML::Node& n, const std::string& field, std::size_t size,
               const char* what) const;

  std::string source_;
  std::filesystem::path base_;
  FieldLines* lines_;
};

// The text of a file, at most rt::kMaxInputFileBytes (4 MiB); ConfigError
// "path:0: (file): cannot be read: <why>" or "path:0: (file): larger than the
// 4 MiB cap" (so /dev/zero fails at once).
std::string read_text_file(const std::string& path);

// A scene or configuration has a few hundred nodes; more is not one of them
// (and would cost yaml-cpp's tree ~200 bytes each).
inline constexpr std::size_t kMaxYamlNodes = 100000;

// What yaml-cpp's tree would hide, checked on its event stream before any
// node is built: a duplicate key in any mapping (yaml-cpp keeps the first)
// "source:line: field: duplicate key (first at line N)"; a key that is not a
// name; more than one document; more than kMaxYamlNodes nodes; and, when
// `top_keys` is not empty, a top-level key not in it "source:line: key:
// unknown field" (found as the parser reaches it: a huge unknown section is
// refused before it is read). Throws ConfigError.
void check_yaml_structure(const std::string& text, const std::string& source,
                          const std::vector<std::string>& top_keys = {});

// Runs parse(root) on the YAML text `text` after check_yaml_structure (with
// `top_keys`); a yaml-cpp exception (bad syntax, or a conversion while
// parsing) becomes "source:line: (yaml): what".
template <typename F>
auto parse_yaml(const std::string& text, const std::string& source,
                const std::vector<std::string>& top_keys, F&& parse)
    -> decltype(parse(YAML::Node())) {
  try {
    check_yaml_structure(text, source, top_keys);
    const YAML::Node root = YAML::Load(text);
    return std::forward<F>(parse)(root);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": (yaml): " + e.msg);
  }
}
template <typename F>
auto parse_yaml(const std::string& text, const std::string& source, F&& parse)
    -> decltype(parse(YAML::Node())) {
  return parse_yaml(text, source, {}, std::forward<F>(parse));
}

// The scene file's top-level sections, and its parser on a checked tree
// (scene_loader.cpp; the vision: section is scene_tracker.cpp's).
extern const std::vector<std::string> kSceneSections;
sim::Scene parse_scene_root(const YAML::Node& root, const std::string& source, FieldLines& lines);

}  // namespace tissueq::system::detail
