#pragma once
// Private to firmware_if_eds: the INI file as raw sections before CiA 306
// interpretation (eds_read.cpp fills it, eds.cpp reads it).
#include <cstddef>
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
// Splits `text` into sections and keys (INI syntax by inih); odd lines are warnings.
void collect(std::string_view text, RawFile& out);
// Whole file into `text`; false with a one-line `error` naming the path
// (cannot open, not regular, over kMaxFileBytes, read error).
bool read_file(const std::string& path, std::string& text, std::string& error);

}  // namespace tissueq::firmware_if::eds
