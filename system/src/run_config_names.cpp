// The names of the run configuration's enums (run_config.hpp).
#include "tissueq/system/run_config.hpp"

namespace tissueq::system {

const char* to_string(ArmBackend b) noexcept {
  return b == ArmBackend::kCan ? "can" : "sim";
}
const char* to_string(CameraBackend b) noexcept {
  switch (b) {
    case CameraBackend::kSim:
      return "sim";
    case CameraBackend::kV4l2:
      return "v4l2";
    case CameraBackend::kVideo:
      return "video";
    case CameraBackend::kImages:
      return "images";
  }
  return "?";
}
const char* to_string(PolicyMode m) noexcept {
  return m == PolicyMode::kTrain ? "train" : "greedy";
}

}  // namespace tissueq::system
