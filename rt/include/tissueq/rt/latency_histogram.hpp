#pragma once
// Fixed-size log-linear histogram of durations in nanoseconds (HdrHistogram's
// layout with 64 sub-buckets per power of two: every recorded value is known to
// within 1/64 = 1.6%, values below 128 ns exactly). No allocation; record() is
// real-time safe and O(1).
#include <array>
#include <cstdint>

namespace tissueq::rt {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 6;  // 64 sub-buckets
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kMaxShift = 36;  // up to ~2^43 ns (2.4 h)
  static constexpr int kBins = (kMaxShift + 2) * kSub;

  void record(std::int64_t ns) noexcept;
  void reset() noexcept;
  void merge(const LatencyHistogram& other) noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t min() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max() const noexcept { return count_ ? max_ : 0; }
  double mean() const noexcept;
  // The value at quantile q in [0, 1]: the upper edge of the bin holding it,
  // clamped to the exact max. 0 when empty.
  std::int64_t quantile(double q) const noexcept;

  static int bin_of(std::int64_t ns) noexcept;
  static std::int64_t bin_upper(int bin) noexcept;

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  long double sum_ = 0;
};

}  // namespace tissueq::rt
