#pragma once
// An RFC 4180 CSV writer (no CSV library in Debian writes one: libfccp reads
// only, libcsv is C and quotes every field): a field holding a comma, a double
// quote, CR or LF is quoted, its quotes doubled; every other field is written
// as is. Records end in LF (RFC 4180 says CRLF; every CSV reader takes LF, and
// the project's other CSVs use it). Not real-time (allocates).
#include <initializer_list>
#include <string>
#include <string_view>

namespace tissueq::system {

class CsvWriter {
 public:
  // One record; `fields` in column order.
  CsvWriter& row(std::initializer_list<std::string_view> fields);
  const std::string& str() const noexcept { return out_; }

 private:
  std::string out_;
};

// One field, quoted when it must be.
std::string csv_field(std::string_view field);

}  // namespace tissueq::system
