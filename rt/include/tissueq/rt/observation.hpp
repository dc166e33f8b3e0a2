#pragma once
// What the vision thread tells the cycle: the two TTPs' pixel positions.
#include <array>
#include <cstdint>

#include "tissueq/rt/status.hpp"
#include "tissueq/rt/task.hpp"

namespace tissueq::rt {

// Why a TTP's position is not usable this frame.
enum class TtpInvalid : std::uint8_t {
  kNone = 0,      // valid
  kMissing,       // no blob found near where it was
  kTooSmall,      // blob much smaller than its usual area (partly covered)
  kMerged,        // one blob holds both TTPs
  kOutsideImage,  // touches the image border / left the view
  kNoFrame,       // no usable frame (camera error, empty or wrong-size frame)
};

const char* to_string(TtpInvalid why) noexcept;

struct TtpObservation {
  double u = 0.0;  // pixel column (x), 0 at the left
  double v = 0.0;  // pixel row (y), 0 at the top
  double area_px = 0.0;
  bool valid = false;
  TtpInvalid why = TtpInvalid::kNoFrame;
};

struct Observation {
  std::array<TtpObservation, kTtps> ttp{};
  std::int64_t frame_stamp_ns = 0;  // capture time of the frame it came from
  std::uint64_t sequence = 0;       // frame sequence number (0: none yet)
  // Why the newest attempt gave no frame (kNone when this Observation comes from
  // a frame). On a camera error the vision thread republishes the last good
  // frame's stamp and sequence with this set, so age checks still see the
  // staleness and the cycle can log why (kTimeout, kIoError, kEndOfStream,
  // kInvalidArgument for an unusable frame).
  rt::Reason frame_error = rt::Reason::kNone;
  bool all_valid() const noexcept { return ttp[0].valid && ttp[1].valid; }
  // True when a frame has been seen and it is at most max_age_ns old at now_ns
  // (both on the same clock: CLOCK_MONOTONIC, or simulated time). Real-time safe.
  bool fresh(std::int64_t now_ns, std::int64_t max_age_ns) const noexcept {
    return sequence != 0 && now_ns - frame_stamp_ns <= max_age_ns;
  }
};

}  // namespace tissueq::rt
