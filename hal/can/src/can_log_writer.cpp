#include "tissueq/hal_can/can_log_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace tissueq::hal_can {

namespace {
// linux/can.h values, spelled out so this formatter does not need the Linux
// headers (the log format is can-utils', not the kernel's).
constexpr std::uint32_t kSffMask = 0x000007FFu;
constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;
constexpr std::uint32_t kErrFlag = 0x20000000u;

std::atomic<unsigned> g_tmp_counter{0};
}  // namespace

std::size_t format_can_log_line(const LoggedFrame& r, std::string_view iface, char* buf,
                                std::size_t n) noexcept {
  namespace ff = firmware_if::frame_flag;
  const firmware_if::CanFrame& f = r.frame;
  char id[16];
  if ((f.flags & ff::kError) != 0)
    std::snprintf(id, sizeof id, "%08X", (f.id & kEffMask) | kErrFlag);
  else if ((f.flags & ff::kExtended) != 0)
    std::snprintf(id, sizeof id, "%08X", f.id & kEffMask);
  else
    std::snprintf(id, sizeof id, "%03X", f.id & kSffMask);
  const unsigned len = f.len > 8 ? 8u : f.len;
  char payload[20] = {};
  // Error frames never carry RTR (lib.c checks RTR for any frame; so do we).
  if ((f.flags & ff::kRemote) != 0) {
    if (len != 0)
      std::snprintf(payload, sizeof payload, "R%u", len);
    else
      std::snprintf(payload, sizeof payload, "R");
  } else {
    for (unsigned i = 0; i < len; ++i)
      std::snprintf(payload + 2 * i, sizeof payload - 2 * i, "%02X", f.data[i]);
  }
  const int w = std::snprintf(buf, n, "(%010llu.%06llu) %.*s %s#%s\n",
                              static_cast<unsigned long long>(r.realtime_us / 1000000u),
                              static_cast<unsigned long long>(r.realtime_us % 1000000u),
                              static_cast<int>(iface.size()), iface.data(), id, payload);
  if (w < 0 || static_cast<std::size_t>(w) >= n) {
    if (n != 0) buf[0] = '\0';
    return 0;
  }
  return static_cast<std::size_t>(w);
}

std::string format_can_log_line(const LoggedFrame& r, std::string_view iface) {
  std::string s(iface.size() + 64, '\0');
  const std::size_t k = format_can_log_line(r, iface, s.data(), s.size());
  s.resize(k);
  return s;
}

CanLogWriter::CanLogWriter(FrameLog& ring, std::string iface, std::string path)
    : ring_(ring), iface_(std::move(iface)), path_(std::move(path)) {}

CanLogWriter::~CanLogWriter() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_relaxed);
    thread_.join();
  }
  if (!committed_) discard();
}

void CanLogWriter::discard() noexcept {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!tmp_.empty()) std::remove(tmp_.c_str());
  tmp_.clear();
}

void CanLogWriter::start() {
  if (file_ != nullptr || committed_) throw std::runtime_error(path_ + ": can log already started");
  // "<path>.tmp.<pid>.<n>": apps/common's temp_path_for pattern (same folder,
  // so the rename is atomic), without depending on the apps' tool kit.
  tmp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_tmp_counter++);
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (file_ == nullptr) {
    const int e = errno;
    tmp_.clear();
    throw std::runtime_error(path_ + ": cannot write the can log: " + std::strerror(e));
  }
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] { run(); });
}

void CanLogWriter::drain_once() noexcept {
  LoggedFrame r;
  char line[128];
  while (ring_.pop(r)) {
    if (write_failed_) continue;  // keep draining so the cycle never sees a full ring
    const std::size_t k = format_can_log_line(r, iface_, line, sizeof line);
    if (k == 0 || std::fwrite(line, 1, k, file_) != k) {
      write_failed_ = true;
      write_errno_ = k == 0 ? ENAMETOOLONG : errno;
      continue;
    }
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void CanLogWriter::run() noexcept {
  while (!stop_.load(std::memory_order_relaxed)) {
    drain_once();
    std::this_thread::sleep_for(std::chrono::milliseconds(kDrainPeriodMs));
  }
}

void CanLogWriter::stop() {
  if (committed_) return;
  if (file_ == nullptr) throw std::runtime_error(path_ + ": can log not started");
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
  drain_once();  // what the cycle pushed after the thread's last pass
  bool ok = !write_failed_;
  int err = write_errno_;
  if (ok && (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0)) {
    ok = false;
    err = errno;
  }
  const bool closed = std::fclose(file_) == 0;
  if (ok && !closed) {
    ok = false;
    err = errno;
  }
  file_ = nullptr;
  if (!ok) {
    discard();
    throw std::runtime_error(path_ + ": writing the can log failed: " + std::strerror(err));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    err = errno;
    discard();
    throw std::runtime_error(path_ +
                             ": cannot rename the can log into place: " + std::strerror(err));
  }
  tmp_.clear();
  committed_ = true;
}

}  // namespace tissueq::hal_can
