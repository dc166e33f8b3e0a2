#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal
// (and never in CI logs). Redraws at most 10 times a second.
#include <chrono>
#include <cstdint>
#include <string>

namespace tissueq::apps {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::uint64_t total);
  ~ProgressBar();
  void update(std::uint64_t done, const std::string& note = {});
  void finish();
  static bool enabled();

 private:
  void draw(std::uint64_t done, const std::string& note);
  std::string label_;
  std::uint64_t total_;
  bool on_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace tissueq::apps
