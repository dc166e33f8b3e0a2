#include "tissueq/apps/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace tissueq::apps {

bool ProgressBar::enabled() {
  const char* ci = std::getenv("CI");
  return isatty(STDERR_FILENO) == 1 && (ci == nullptr || *ci == '\0');
}

ProgressBar::ProgressBar(std::string label, std::uint64_t total)
    : label_(std::move(label)), total_(total ? total : 1), on_(enabled()) {
  start_ = last_ = std::chrono::steady_clock::now();
}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::update(std::uint64_t done, const std::string& note) {
  if (!on_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(done, note);
}

void ProgressBar::draw(std::uint64_t done, const std::string& note) {
  constexpr int kWidth = 30;
  const double frac =
      static_cast<double>(done > total_ ? total_ : done) / static_cast<double>(total_);
  const int fill = static_cast<int>(frac * kWidth);
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = frac > 0 ? secs * (1.0 - frac) / frac : 0.0;
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < fill ? '#' : '.';
  bar[kWidth] = '\0';
  std::fprintf(stderr, "\r%s [%s] %3.0f%% %llu/%llu %.1fs eta %.1fs %s\x1b[K", label_.c_str(), bar,
               frac * 100.0, static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total_), secs, eta, note.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!on_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\n");
}

}  // namespace tissueq::apps
