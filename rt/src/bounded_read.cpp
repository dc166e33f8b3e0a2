// Reading a small input file whole, up to a cap (bounded_read.hpp).
#include "tissueq/rt/bounded_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tissueq::rt {

namespace {

std::string cap_text(std::size_t cap) {
  return cap % (std::size_t{1} << 20) == 0 ? std::to_string(cap >> 20) + " MiB"
                                           : std::to_string(cap) + " bytes";
}

}  // namespace

std::string read_file_bounded(const std::string& path, std::string& out, std::size_t cap) {
  out.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::string("cannot be read: ") + std::strerror(errno);
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > cap) {
    ::close(fd);
    return "larger than the " + cap_text(cap) + " cap (" + std::to_string(st.st_size) + " bytes)";
  }
  // Read at most cap + 1 bytes: one more than allowed says "too large" for a
  // device or pipe whose size fstat does not know.
  char buf[65536];
  std::string error;
  while (out.size() <= cap) {
    const std::size_t want = std::min(sizeof buf, cap + 1 - out.size());
    const ssize_t n = ::read(fd, buf, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = std::string("cannot be read: ") + std::strerror(errno);
      break;
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (error.empty() && out.size() > cap) error = "larger than the " + cap_text(cap) + " cap";
  if (!error.empty()) out.clear();
  return error;
}

}  // namespace tissueq::rt
