#pragma once
// Shared by the test_run_config sources: the error line a run configuration
// gives, and the folder of the shipped configs.
#include <string>

#include "tissueq/system/run_config.hpp"

namespace tissueq::system::testing {

inline const std::string kConfigsDir = std::string(TISSUEQ_SOURCE_DIR) + "/configs/";

// The error line parsing `text` (as `source`) gives; "" if it loads.
inline std::string error_of(const std::string& text, const std::string& source = "/cfg/bad.yaml") {
  try {
    (void)parse_run_config(text, source);
  } catch (const RunConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tissueq::system::testing
