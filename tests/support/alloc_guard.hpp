#pragma once
// Counts heap allocations made on the current thread while armed. Linking
// alloc_guard.cpp into a test binary interposes operator new/delete (every
// form) and malloc/calloc/realloc/free/posix_memalign/aligned_alloc/memalign, so
// allocations from the C++ runtime and
// from C libraries are both seen. Used to hold cycle code to "no allocation
// after start-up".
#include <cstdint>

namespace tissueq::test {

// Starts counting on this thread (resets the count).
void alloc_guard_arm() noexcept;
// Stops counting on this thread and returns how many allocations were seen.
std::uint64_t alloc_guard_disarm() noexcept;
// Allocations counted so far on this thread while armed.
std::uint64_t alloc_guard_count() noexcept;
// True when malloc/free are interposed too (not under sanitizers, which own them).
bool alloc_guard_sees_malloc() noexcept;

// RAII form: counts while alive.
class AllocGuard {
 public:
  AllocGuard() noexcept { alloc_guard_arm(); }
  ~AllocGuard() { alloc_guard_disarm(); }
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;
  std::uint64_t count() const noexcept { return alloc_guard_count(); }
};

}  // namespace tissueq::test
