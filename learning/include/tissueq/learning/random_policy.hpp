#pragma once
// Baseline: uniformly random actions from our own seeded stream (what epsilon = 1
// does). What any learner must beat on the same seeds.
#include <cstdint>

#include "tissueq/learning/rng.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

class RandomPolicy {
 public:
  explicit RandomPolicy(std::uint64_t seed = 1) noexcept : rng_(seed) {}
  // An action index uniform in [0, 25). Real-time safe.
  int select() noexcept { return rng_.below(kActions); }
  int select(const State&) noexcept { return select(); }

 private:
  Rng rng_;
};

}  // namespace tissueq::learning
