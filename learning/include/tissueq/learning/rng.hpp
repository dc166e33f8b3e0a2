#pragma once
// Our own seeded PRNG: xoshiro256** (Blackman & Vigna, 2018) seeded through
// SplitMix64, with uniform doubles and integers written out here instead of
// std::*_distribution, whose algorithms differ between standard libraries. One
// seed gives the same sequence on every machine and compiler.
#include <array>
#include <cstddef>
#include <cstdint>

namespace tissueq::learning {

// SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference code): one step.
inline constexpr std::uint64_t splitmix64_next(std::uint64_t& x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit constexpr Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  // Restarts the sequence of `seed`. The state is four SplitMix64 outputs (never
  // all zero). Real-time safe.
  constexpr void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& word : s_) word = splitmix64_next(x);
  }

  // Next 64 random bits (xoshiro256**). Real-time safe.
  constexpr std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1): the top 53 bits scaled by 2^-53 (exact in a double).
  constexpr double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n) for 0 < n <= 2^32 (n <= 0 gives 0): the top 32
  // bits times n, shifted (Lemire's multiply-shift without the rejection step,
  // so the call is branch-free and bounded; the bias is below n / 2^32).
  // The four state words (a checkpoint's copy) and back. Real-time safe.
  using State = std::array<std::uint64_t, 4>;
  constexpr State state() const noexcept { return {s_[0], s_[1], s_[2], s_[3]}; }
  constexpr void set_state(const State& st) noexcept {
    for (int i = 0; i < 4; ++i) s_[i] = st[static_cast<std::size_t>(i)];
  }

  constexpr int below(int n) noexcept {
    if (n <= 0) return 0;
    return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t s_[4]{};
};

}  // namespace tissueq::learning
