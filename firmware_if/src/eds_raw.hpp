#pragma once
// Private to firmware_if_eds: the INI file as raw sections before CiA 306
// interpretation (eds_read.cpp fills it, eds.cpp reads it).
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tissueq/firmware_if/eds.hpp"

namespace tissueq::firmware_if::eds {

struct RawKey {
  std::string key;
  std::string value;
  int line = 0;
};

struct RawSection {
  std::string name;  // as written
  int line = 0;      // line of its first key (inih reports no empty section)
  std::vector<RawKey> keys;
  // The key, case-insensitively (CiA 306 keys are not case-sensitive); null if absent.
  const RawKey* get(std::string_view key) const;
};

struct RawFile {
  std::vector<RawSection> sections;
  std::map<std::string, std::size_t> index;  // lower-case name -> position
  std::vector<Warning> warnings;
};

std::string lower(std::string_view s);
// Case-insensitive equality (ASCII), without allocating.
bool iequal(std::string_view a, std::string_view b);
// Splits `text` into sections and keys (INI syntax by inih); odd lines are warnings.
void collect(std::string_view text, RawFile& out);
// Whole file into `text`; false with a one-line `error` naming the path
// (cannot open, not regular, over kMaxFileBytes, read error).
bool read_file(const std::string& path, std::string& text, std::string& error);

// CiA 306 helpers shared by eds.cpp and eds_objects.cpp.
bool hex_digits(std::string_view s, std::size_t n_min, std::size_t n_max, unsigned& out);
std::string to_hex4(unsigned v);  // "1A00"
bool is_string_type(std::uint16_t data_type);
EdsAccess parse_access(std::string_view s);

// Turns raw sections into the Eds model (warnings into e.warnings).
class Interpreter {
 public:
  Interpreter(const RawFile& raw, Eds& e) : raw_(raw), e_(e) {}
  void run();

 private:
  void warn(const RawSection& s, const RawKey* k, const std::string& text) {
    e_.warnings.push_back(
        {k != nullptr ? k->line : s.line, s.name, k != nullptr ? k->key : "", text});
  }
  bool number(const RawSection& s, const RawKey& k, std::int64_t& out, bool* node = nullptr);
  template <class T>
  void unsigned_key(const RawSection& s, const char* key, T& out, std::int64_t max);
  void file_info(const RawSection& s);
  void device_info(const RawSection& s);
  void commissioning(const RawSection& s);
  void object_list(const RawSection& s, std::vector<std::uint16_t>& list);
  void object_section(const RawSection& s, std::uint16_t index, int sub);
  void entry_keys(const RawSection& s, Entry& en);
  void compact(const RawSection& s, const Object& o, const Entry& proto);
  void check_objects();
  void ignore_known(const RawSection& s, std::initializer_list<const char*> known);

  const RawFile& raw_;
  Eds& e_;
};

template <class T>
void Interpreter::unsigned_key(const RawSection& s, const char* key, T& out, std::int64_t max) {
  const RawKey* k = s.get(key);
  std::int64_t v = 0;
  if (k == nullptr || !number(s, *k, v)) return;
  if (v < 0 || v > max) {
    warn(s, k, "value " + k->value + " out of range 0.." + std::to_string(max));
    return;
  }
  out = static_cast<T>(v);
}

}  // namespace tissueq::firmware_if::eds
