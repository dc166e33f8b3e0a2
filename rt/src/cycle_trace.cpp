#include "tissueq/rt/cycle_trace.hpp"

#include <sys/resource.h>

#include <algorithm>

namespace tissueq::rt {

bool read_thread_usage(ThreadUsage& out) noexcept {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) {
    out = ThreadUsage{};
    return false;
  }
  out.minor_faults = ru.ru_minflt;
  out.major_faults = ru.ru_majflt;
  out.voluntary_switches = ru.ru_nvcsw;
  out.involuntary_switches = ru.ru_nivcsw;
  return true;
}

CycleTrace::CycleTrace(int keep) noexcept : keep_(std::clamp(keep, 1, kMaxKept)) {}

void CycleTrace::reset() noexcept {
  size_ = 0;
  fastest_ = 0;
  offered_ = 0;
}

void CycleTrace::find_fastest() noexcept {
  fastest_ = 0;
  for (int i = 1; i < size_; ++i) {
    if (kept_[static_cast<std::size_t>(i)].lateness_ns() <
        kept_[static_cast<std::size_t>(fastest_)].lateness_ns())
      fastest_ = i;
  }
}

void CycleTrace::offer(const CycleTraceRecord& r) noexcept {
  ++offered_;
  if (size_ < keep_) {
    kept_[static_cast<std::size_t>(size_++)] = r;
    find_fastest();
    return;
  }
  if (r.lateness_ns() <= kept_[static_cast<std::size_t>(fastest_)].lateness_ns()) return;
  kept_[static_cast<std::size_t>(fastest_)] = r;
  find_fastest();
}

int CycleTrace::sorted(std::array<CycleTraceRecord, kMaxKept>& out) const noexcept {
  std::copy(kept_.begin(), kept_.begin() + size_, out.begin());
  std::sort(out.begin(), out.begin() + size_,
            [](const CycleTraceRecord& a, const CycleTraceRecord& b) {
              return a.lateness_ns() > b.lateness_ns();
            });
  return size_;
}

}  // namespace tissueq::rt
