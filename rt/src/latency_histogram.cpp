#include "tissueq/rt/latency_histogram.hpp"

#include <bit>
#include <cmath>

namespace tissueq::rt {

int LatencyHistogram::bin_of(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const auto v = static_cast<std::uint64_t>(ns);
  if (v < 2 * kSub) return static_cast<int>(v);    // exact below 128 ns
  int shift = std::bit_width(v) - (kSubBits + 1);  // v >> shift in [64, 127]
  if (shift > kMaxShift) return kBins - 1;
  return shift * kSub + static_cast<int>(v >> shift);
}

std::int64_t LatencyHistogram::bin_upper(int bin) noexcept {
  if (bin < 2 * kSub) return bin;
  const int shift = bin / kSub - 1;
  const std::int64_t mantissa = bin % kSub + kSub;
  return ((mantissa + 1) << shift) - 1;
}

void LatencyHistogram::record(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  ++bins_[static_cast<std::size_t>(bin_of(ns))];
  if (count_ == 0 || ns < min_) min_ = ns;
  if (count_ == 0 || ns > max_) max_ = ns;
  ++count_;
  sum_ += static_cast<long double>(ns);
}

void LatencyHistogram::reset() noexcept {
  *this = LatencyHistogram{};
}

void LatencyHistogram::merge(const LatencyHistogram& o) noexcept {
  if (o.count_ == 0) return;
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
  if (count_ == 0 || o.min_ < min_) min_ = o.min_;
  if (count_ == 0 || o.max_ > max_) max_ = o.max_;
  count_ += o.count_;
  sum_ += o.sum_;
}

double LatencyHistogram::mean() const noexcept {
  return count_ ? static_cast<double>(sum_ / static_cast<long double>(count_)) : 0.0;
}

std::int64_t LatencyHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0;
  if (q <= 0.0) return min_;
  if (q >= 1.0) return max_;
  // The rank of the q-quantile among count_ sorted values (nearest rank).
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) {
      const std::int64_t up = bin_upper(static_cast<int>(i));
      return up > max_ ? max_ : (up < min_ ? min_ : up);
    }
  }
  return max_;
}

}  // namespace tissueq::rt
