#pragma once
// What the vision thread tells the cycle: the two TTPs' pixel positions.
#include <array>
#include <cstdint>

namespace tissueq::control {

inline constexpr int kTtps = 2;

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
  bool all_valid() const noexcept { return ttp[0].valid && ttp[1].valid; }
};

}  // namespace tissueq::control
