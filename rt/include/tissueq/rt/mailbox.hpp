#pragma once
// Lock-free latest-value mailbox for one writer thread and one reader thread
// (vision thread -> real-time cycle). A triple buffer: each side owns one slot,
// the third is exchanged through one atomic. Both sides are wait-free: a write
// never waits for the reader, a read never waits for the writer, and the reader
// always gets the newest complete value. T must be trivially copyable.
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace tissueq::rt {

template <typename T>
class LatestMailbox {
  static_assert(std::is_trivially_copyable_v<T>, "LatestMailbox holds trivially copyable values");

 public:
  // Writer side. Real-time safe: yes (one copy, one atomic exchange).
  void publish(const T& value) noexcept {
    slots_[back_] = value;
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  // Reader side. Real-time safe: yes. Returns true and copies the newest value
  // into `out` if one was published since the last successful take; false
  // (out untouched) otherwise.
  bool take(T& out) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    out = slots_[front_];
    return true;
  }

  // Reader side: the value last taken (valid after one successful take()).
  const T& last() const noexcept { return slots_[front_]; }

  std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndex = 0x3;
  T slots_[3]{};
  std::uint8_t back_ = 0;   // writer's slot
  std::uint8_t front_ = 1;  // reader's slot
  std::atomic<std::uint8_t> middle_{2};
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace tissueq::rt
