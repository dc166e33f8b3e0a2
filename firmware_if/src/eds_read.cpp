// EDS/DCF file reading: the INI syntax through inih (ini_parse_stream with our
// own line reader, which numbers lines and cuts over-long ones), collected
// into raw sections; eds.cpp interprets them.
#include <ini.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "eds_raw.hpp"

namespace tissueq::firmware_if::eds {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

const RawKey* RawSection::get(std::string_view key) const {
  const RawKey* found = nullptr;
  for (const RawKey& r : keys)
    if (iequal(r.key, key)) found = &r;  // the last one wins (duplicates are warned)
  return found;
}

namespace {

struct Collector {
  std::string_view text;
  std::size_t pos = 0;
  int line = 0;
  RawFile* out = nullptr;
};

// inih's reader: one line per call (without its newline), numbered; a line
// longer than the buffer (inih's INI_MAX_LINE) is cut and the rest skipped.
char* read_line(char* str, int num, void* stream) {
  auto* c = static_cast<Collector*>(stream);
  if (c->pos >= c->text.size() || num < 2) return nullptr;
  ++c->line;
  std::size_t end = c->text.find('\n', c->pos);
  if (end == std::string_view::npos) end = c->text.size();
  std::size_t len = end - c->pos;
  if (len > 0 && c->text[c->pos + len - 1] == '\r') --len;
  const std::size_t cap = static_cast<std::size_t>(num) - 1;
  if (len > cap) {
    c->out->warnings.push_back(
        {c->line, "", "",
         "line longer than " + std::to_string(cap) + " characters: cut there (inih's line limit)"});
    len = cap;
  }
  std::memcpy(str, c->text.data() + c->pos, len);
  str[len] = '\0';
  c->pos = end + 1;
  return str;
}

int on_key(void* user, const char* section, const char* name, const char* value) {
  auto* c = static_cast<Collector*>(user);
  RawFile& f = *c->out;
  const std::string key = lower(section);
  auto it = f.index.find(key);
  if (it == f.index.end()) {
    it = f.index.emplace(key, f.sections.size()).first;
    f.sections.push_back(RawSection{section, c->line, {}});
  }
  RawSection& s = f.sections[it->second];
  if (s.get(name) != nullptr)
    f.warnings.push_back({c->line, s.name, name, "key given twice: the last value is used"});
  s.keys.push_back(RawKey{name, value, c->line});
  return 1;
}

}  // namespace

void collect(std::string_view text, RawFile& out) {
  Collector c{text, 0, 0, &out};
  // Skip a UTF-8 byte-order mark ourselves (inih does too, but only in its own readers).
  if (c.text.substr(0, 3) == "\xEF\xBB\xBF") c.pos = 3;
  const int first_error = ini_parse_stream(read_line, &c, on_key, &c);
  if (first_error > 0) {
    // inih goes on after a bad line but tells only the first one.
    out.warnings.push_back(
        {first_error, "", "", "not a [section], key=value or comment line: ignored"});
  }
}

bool read_file(const std::string& path, std::string& text, std::string& error) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + (errno != 0 ? std::strerror(errno) : "unknown error");
    return false;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) {
    error = path + ": cannot read (not a regular file?)";
    return false;
  }
  if (static_cast<std::size_t>(size) > kMaxFileBytes) {
    error = path + ": " + std::to_string(size) + " bytes, over the " +
            std::to_string(kMaxFileBytes) + "-byte cap of an EDS/DCF";
    return false;
  }
  in.seekg(0, std::ios::beg);
  // At most one byte past the cap: a device says size 0 and may never end
  // (/dev/zero grew memory until killed, issue 15).
  text.clear();
  char buf[65536];
  while (text.size() <= kMaxFileBytes && in.read(buf, sizeof buf).gcount() > 0)
    text.append(buf, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    error = path + ": read error: " + std::strerror(errno);
    return false;
  }
  if (text.size() > kMaxFileBytes) {
    text.clear();
    error = path + ": over the " + std::to_string(kMaxFileBytes) +
            "-byte cap of an EDS/DCF (a device or pipe?)";
    return false;
  }
  return true;
}

}  // namespace tissueq::firmware_if::eds
