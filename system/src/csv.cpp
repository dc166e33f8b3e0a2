#include "tissueq/system/csv.hpp"

namespace tissueq::system {

std::string csv_field(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string q = "\"";
  for (const char c : field) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

CsvWriter& CsvWriter::row(std::initializer_list<std::string_view> fields) {
  bool first = true;
  for (const std::string_view f : fields) {
    if (!first) out_ += ',';
    first = false;
    out_ += csv_field(f);
  }
  out_ += '\n';
  return *this;
}

}  // namespace tissueq::system
