#pragma once
// Where the background's threads may run (private to tissueq::system, used
// by Background for BackgroundOptions::cpus): the threads a thread creates
// inherit its CPU mask, so building and starting the plant, the renderer
// (llvmpipe's workers are made with the OSMesa context), the vision loop (and
// OpenCV's pool, made in it) and the log writer under a ScopedAffinity keeps
// all of them on `cpus`. Not real-time.
#include <pthread.h>
#include <sched.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tissueq::system::detail {

// The calling thread on `cpus` while it lives, its old mask back afterwards.
// Empty `cpus`: nothing changes. Throws std::runtime_error if refused.
class ScopedAffinity {
 public:
  explicit ScopedAffinity(const std::vector<int>& cpus) {
    if (cpus.empty()) return;
    if (pthread_getaffinity_np(pthread_self(), sizeof old_, &old_) != 0)
      throw std::runtime_error("cannot read the thread's CPU affinity");
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : cpus) CPU_SET(c, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
      throw std::runtime_error("CPU affinity " + std::to_string(cpus.front()) + "...: refused");
    active_ = true;
  }
  ~ScopedAffinity() {
    if (active_) (void)pthread_setaffinity_np(pthread_self(), sizeof old_, &old_);
  }
  ScopedAffinity(const ScopedAffinity&) = delete;
  ScopedAffinity& operator=(const ScopedAffinity&) = delete;

 private:
  cpu_set_t old_{};
  bool active_ = false;
};

}  // namespace tissueq::system::detail
