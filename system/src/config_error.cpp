// ConfigError lines for fields checked after parsing (config_error.hpp).
#include "tissueq/system/config_error.hpp"

namespace tissueq::system {

void fail_at_field(const std::string& source, const FieldLines& lines, const std::string& field,
                   const std::string& what) {
  int line = 0;
  for (std::string f = field; !f.empty();) {
    if (auto it = lines.find(f); it != lines.end()) {
      line = it->second;
      break;
    }
    const auto cut = f.find_last_of(".[");
    f = cut == std::string::npos ? std::string() : f.substr(0, cut);
  }
  throw ConfigError(source + ":" + std::to_string(line) + ": " + field + ": " + what);
}

}  // namespace tissueq::system
