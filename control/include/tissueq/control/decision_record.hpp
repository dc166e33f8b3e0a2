#pragma once
// One row per decision (train.csv / test.csv), pushed by the controller into a
// LogRing and written to files by a non-real-time drain.
#include <array>
#include <cstdint>

#include "tissueq/hal/types.hpp"

namespace tissueq::control {

struct DecisionRecord {
  std::int64_t t_ns = 0;          // time of the observation
  std::int32_t episode = 0;       // 0-based
  std::int32_t index = 0;         // decision index in the episode (0-based)
  std::int32_t action = -1;       // action taken before this observation (-1: none yet)
  std::int32_t next_action = -1;  // action chosen from this observation (-1: none)
  double reward = 0.0;            // R(s) of this observation
  double error_px = 0.0;          // |e| of this observation
  double epsilon = 0.0;
  double alpha = 0.0;
  double q = 0.0;  // Q(s_prev, action)
  double td_error = 0.0;
  bool occluded = false;                             // this observation was invalid
  bool updated = false;                              // the weights changed
  bool explored = false;                             // next_action was a random draw
  std::array<double, 4> ttp_px{};                    // t1u, t1v, t2u, t2v as used
  std::array<std::uint8_t, 2> ttp_why{};             // rt::TtpInvalid of each TTP (0: valid)
  std::array<hal::Vec2, rt::kGraspers> grasper_m{};  // setpoints at the observation
};

}  // namespace tissueq::control
