// The structure check that runs on a YAML text before any node is built
// (yaml_reader.hpp check_yaml_structure): yaml-cpp's event parser, no tree.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <map>
#include <sstream>
#include <vector>

#include "yaml_reader.hpp"

namespace tissueq::system::detail {

namespace {

// One open mapping or sequence: its field path, and for a mapping the keys
// seen (name -> line) and whether the next node is a key.
struct Level {
  bool map = false;
  std::string path;
  std::map<std::string, int> keys;
  bool expect_key = true;
  std::string key;        // the current value's key (mapping)
  std::size_t index = 0;  // the next element's index (sequence)
};

class StructureCheck final : public YAML::EventHandler {
 public:
  StructureCheck(const std::string& source, const std::vector<std::string>& top_keys)
      : source_(source), top_keys_(top_keys) {}

  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents_ > 1) fail(m, "(yaml)", "more than one document (a second '---')");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { leaf(m, nullptr); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { leaf(m, nullptr); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    leaf(m, &value);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(m, false);
  }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(m, true);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }

 private:
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& field,
                         const std::string& what) const {
    throw ConfigError(source_ + ":" + std::to_string(m.line + 1) + ": " + field + ": " + what);
  }

  // Counts a node and returns the field path it is the value of; when it is a
  // mapping's key instead, checks it (plain, not seen before, known at the
  // top level) and returns nullptr.
  const std::string* place(const YAML::Mark& m, const std::string* key_text) {
    if (++nodes_ > kMaxYamlNodes)
      fail(m, "(yaml)", "more than " + std::to_string(kMaxYamlNodes) + " nodes");
    if (levels_.empty()) {
      path_.clear();
      return &path_;
    }
    Level& l = levels_.back();
    if (!l.map) {
      path_ = l.path + "[" + std::to_string(l.index++) + "]";
      return &path_;
    }
    if (!l.expect_key) {
      l.expect_key = true;
      path_ = l.path.empty() ? l.key : l.path + "." + l.key;
      return &path_;
    }
    if (key_text == nullptr) fail(m, l.path.empty() ? "(top level)" : l.path, "keys must be names");
    const std::string field = l.path.empty() ? *key_text : l.path + "." + *key_text;
    if (const auto it = l.keys.find(*key_text); it != l.keys.end())
      fail(m, field, "duplicate key (first at line " + std::to_string(it->second) + ")");
    if (levels_.size() == 1 && !top_keys_.empty()) {
      bool known = false;
      for (const std::string& k : top_keys_) known = known || k == *key_text;
      if (!known) fail(m, field, "unknown field");
    }
    l.keys.emplace(*key_text, m.line + 1);
    l.key = *key_text;
    l.expect_key = false;
    return nullptr;
  }

  void leaf(const YAML::Mark& m, const std::string* value) { place(m, value); }
  void open(const YAML::Mark& m, bool map) {
    Level l;
    l.map = map;
    l.path = *place(m, nullptr);  // a key is a name: never a collection

    levels_.push_back(std::move(l));
  }
  void close() {
    if (!levels_.empty()) levels_.pop_back();
  }

  const std::string& source_;
  const std::vector<std::string>& top_keys_;
  std::vector<Level> levels_;
  std::string path_;
  std::size_t nodes_ = 0;
  int documents_ = 0;
};

}  // namespace

void check_yaml_structure(const std::string& text, const std::string& source,
                          const std::vector<std::string>& top_keys) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StructureCheck check(source, top_keys);
  while (parser.HandleNextDocument(check)) {
  }
}

}  // namespace tissueq::system::detail
