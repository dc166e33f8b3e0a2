#include "tissueq/rt/observation.hpp"

namespace tissueq::rt {

const char* to_string(TtpInvalid why) noexcept {
  switch (why) {
    case TtpInvalid::kNone:
      return "valid";
    case TtpInvalid::kMissing:
      return "missing";
    case TtpInvalid::kTooSmall:
      return "too_small";
    case TtpInvalid::kMerged:
      return "merged";
    case TtpInvalid::kOutsideImage:
      return "outside_image";
    case TtpInvalid::kNoFrame:
      return "no_frame";
  }
  return "unknown";
}

}  // namespace tissueq::rt
