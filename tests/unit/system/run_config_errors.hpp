#pragma once
// Shared by the test_run_config sources: the error line a run configuration
// gives, the folder of the shipped configs, and a one-place edit of a config text.
#include <gtest/gtest.h>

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

// `t` with its first `from` replaced by `to` (a test failure if absent).
inline std::string edit(std::string t, const std::string& from, const std::string& to) {
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? t : t.replace(at, from.size(), to);
}

}  // namespace tissueq::system::testing
