#include <cerrno>
#include <ctime>

#include "tissueq/rt/clock.hpp"

namespace tissueq::rt {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}

Status MonotonicClock::wait_until(std::int64_t t_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  // Absolute deadline: an EINTR simply resumes toward the same instant.
  for (int tries = 0; tries < 16; ++tries) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return Status::ok();
    if (rc != EINTR) return Status::error(Reason::kIoError);
  }
  return Status::error(Reason::kIoError);
}

}  // namespace tissueq::rt
