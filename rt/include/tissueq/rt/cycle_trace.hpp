#pragma once
// The per-cycle trace of the realtime executor (`tissueq bench loop --trace N`):
// each cycle's phases timed and the cycle thread's own getrusage(RUSAGE_THREAD)
// counters (page faults, voluntary and involuntary context switches) split into
// the sleep before the cycle and the cycle's work, kept for the N slowest
// cycles only. Fixed size: offer() never allocates, so tracing does not itself
// allocate in the cycle; it does add two getrusage calls per cycle (their cost
// is the record's usage_ns).
#include <array>
#include <cstdint>

namespace tissueq::rt {

// getrusage(RUSAGE_THREAD) counters of the calling thread.
struct ThreadUsage {
  std::int64_t minor_faults = 0;
  std::int64_t major_faults = 0;
  std::int64_t voluntary_switches = 0;
  std::int64_t involuntary_switches = 0;
  // a - b, field by field.
  friend ThreadUsage operator-(const ThreadUsage& a, const ThreadUsage& b) noexcept {
    return {a.minor_faults - b.minor_faults, a.major_faults - b.major_faults,
            a.voluntary_switches - b.voluntary_switches,
            a.involuntary_switches - b.involuntary_switches};
  }
};

// Reads the calling thread's counters. true: read; false: getrusage failed
// (`out` zeroed). Real-time safe: one system call, no allocation.
bool read_thread_usage(ThreadUsage& out) noexcept;

// One cycle, CLOCK_MONOTONIC nanoseconds.
struct CycleTraceRecord {
  std::uint64_t index = 0;
  std::int64_t start_ns = 0;  // the period's nominal start (when the sleep should end)
  std::int64_t woke_ns = 0;   // read right after clock_nanosleep returned
  std::int64_t usage_ns = 0;  // the getrusage after the wake-up took this long
  std::int64_t task_ns = 0;   // task.cycle() returned
  ThreadUsage sleep;          // from the previous cycle's end to the wake-up
  ThreadUsage work;           // from the wake-up to task.cycle()'s return
  std::int64_t wakeup_ns() const noexcept { return woke_ns - start_ns; }
  std::int64_t compute_ns() const noexcept { return task_ns - woke_ns - usage_ns; }
  // How late the cycle's work ended after its period began: the rank.
  std::int64_t lateness_ns() const noexcept { return task_ns - start_ns; }
};

// The `keep` slowest cycles by lateness_ns(); keep is clamped to 1..kMaxKept.
// One writer (the cycle thread); read the records after the loop ended.
class CycleTrace {
 public:
  static constexpr int kMaxKept = 256;

  explicit CycleTrace(int keep = 20) noexcept;

  // Keeps `r` if it is later than the fastest kept one (or there is room).
  // Real-time safe: O(keep) only when `r` is kept, no allocation.
  void offer(const CycleTraceRecord& r) noexcept;
  void reset() noexcept;

  int keep() const noexcept { return keep_; }
  int size() const noexcept { return size_; }
  std::uint64_t offered() const noexcept { return offered_; }
  // The kept records, unordered (sorted() orders a copy, slowest first).
  const CycleTraceRecord& at(int i) const noexcept { return kept_[static_cast<std::size_t>(i)]; }
  // Copies the kept records into `out`, slowest first; returns how many.
  int sorted(std::array<CycleTraceRecord, kMaxKept>& out) const noexcept;

 private:
  void find_fastest() noexcept;

  std::array<CycleTraceRecord, kMaxKept> kept_{};
  int keep_;
  int size_ = 0;
  int fastest_ = 0;  // index of the kept record with the least lateness
  std::uint64_t offered_ = 0;
};

}  // namespace tissueq::rt
