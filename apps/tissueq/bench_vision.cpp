// `tissueq bench vision`: time per 640x480 frame of our TTP tracker and, on the
// same frames in the same run (interleaved frame by frame, alternating which
// goes first), of
// the bare OpenCV calls it is made of (vision::BarePipeline on the very rects the
// tracker searched). Both search modes: gated (default) and full frame (the
// paper's literal pipeline). Frames are synthetic (moving TTPs, noise sigma 4);
// drawing them is not timed.
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"
#include "tissueq/vision/bare_pipeline.hpp"
#include "tissueq/vision/synthetic_frames.hpp"
#include "tissueq/vision/ttp_tracker.hpp"

namespace tissueq::cli {

namespace {

using namespace vision;

struct VisionBenchOptions {
  int frames = 600;
  int threads = 1;
  std::string json;
};

double quantile(std::vector<double> xs, double q) {
  if (xs.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(xs.size())));
  return xs[std::min(rank == 0 ? 0 : rank - 1, xs.size() - 1)];
}

SyntheticFrame bench_frame(int k) {
  SyntheticFrame f;
  const double t = 0.037 * k;
  f.ttp[0] = {200 + 120 * std::sin(t), 240 + 150 * std::sin(1.7 * t + 0.3), 8.0};
  f.ttp[1] = {450 + 100 * std::cos(1.3 * t), 240 + 140 * std::cos(0.9 * t), 9.0};
  f.noise_sigma = 4;
  f.seed = static_cast<std::uint64_t>(k) + 1;
  return f;
}

nlohmann::json stats(const std::vector<double>& us) {
  return {{"median_us", quantile(us, 0.5)},
          {"p99_us", quantile(us, 0.99)},
          {"max_us", quantile(us, 1.0)}};
}

nlohmann::json run_mode(SearchMode mode, int frames, apps::ProgressBar& bar, int& done) {
  TrackerConfig cfg;
  cfg.search = mode;
  TtpTracker tracker(cfg);
  BarePipeline bare;
  std::vector<double> ours_us, bare_us;
  cv::Mat rgb;
  long valid = 0;
  using clock = std::chrono::steady_clock;
  for (int k = 0; k < frames; ++k) {
    draw_synthetic(bench_frame(k), rgb);
    hal::FrameBuffer fb;
    fb.data = rgb.ptr<std::uint8_t>();
    fb.width = rgb.cols;
    fb.height = rgb.rows;
    fb.capacity = rgb.total() * rgb.elemSize();
    hal::FrameInfo info;
    info.sequence = static_cast<std::uint64_t>(k) + 1;
    rt::Observation obs;
    std::array<SearchRect, 2> rects{};
    int nrects = 0;
    auto time_ours = [&] {
      const auto a = clock::now();
      const rt::Status st = tracker.track(fb, info, obs);
      const auto b = clock::now();
      if (!st.is_ok())
        throw std::runtime_error(std::string("bench vision: ") + tracker.last_error());
      ours_us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
      nrects = tracker.search_rect_count();
      std::copy_n(tracker.search_rects(), nrects, rects.begin());
      if (nrects <= 0) throw std::runtime_error("bench vision: the tracker searched nothing");
    };
    auto time_bare = [&] {
      const auto a = clock::now();
      bare.run(rgb, cfg, rects.data(), nrects);
      const auto b = clock::now();
      bare_us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
    };
    // The bare calls run on the rects the tracker searches in this frame; which
    // of the two runs first alternates, so neither always gets the warm cache.
    if (k % 2 == 0 || k == 0) {
      time_ours();
      time_bare();
    } else {
      nrects = tracker.plan_search(rects);
      time_bare();
      time_ours();
    }
    valid += (obs.ttp[0].valid ? 1 : 0) + (obs.ttp[1].valid ? 1 : 0);
    bar.update(static_cast<std::uint64_t>(++done));
  }
  // The first frame allocates the buffers and searches the whole frame; leave it out.
  ours_us.erase(ours_us.begin());
  bare_us.erase(bare_us.begin());
  const double ours_med = quantile(ours_us, 0.5);
  const double bare_med = quantile(bare_us, 0.5);
  return {{"ours", stats(ours_us)},
          {"bare_opencv", stats(bare_us)},
          {"ratio_ours_over_bare_median", bare_med > 0 ? ours_med / bare_med : 0.0},
          {"valid_fraction", static_cast<double>(valid) / (2.0 * frames)}};
}

int run_vision(const VisionBenchOptions& o) {
  if (o.frames < 10 || o.frames > 100000) throw UsageError("--frames: must be in [10, 100000]");
  if (o.threads < 0 || o.threads > 64) throw UsageError("--threads: must be in [0, 64]");
  cv::setNumThreads(o.threads);
  apps::ProgressBar bar("bench vision", static_cast<std::uint64_t>(2 * o.frames));
  int done = 0;
  const nlohmann::json gated = run_mode(SearchMode::kGated, o.frames, bar, done);
  const nlohmann::json full = run_mode(SearchMode::kFullFrame, o.frames, bar, done);
  bar.finish();
  const nlohmann::json j = {
      {"bench", "vision"},
      {"width", 640},
      {"height", 480},
      {"frames", o.frames},
      {"opencv_threads", o.threads},
      {"opencv_version", CV_VERSION},
      {"goals", {{"ratio_max", 1.2}, {"ours_median_us_max", 1000}}},
      {"gated", gated},
      {"full_frame", full},
  };
  const std::string text = j.dump(2) + "\n";
  std::cout << text;
  if (!o.json.empty()) apps::write_file_atomic(o.json, text);
  return 0;
}

}  // namespace

void register_bench_vision(CLI::App& bench, Registry& reg) {
  auto o = std::make_shared<VisionBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "vision", "TTP tracker time per 640x480 frame beside the bare OpenCV calls");
  sub->add_option("--frames", o->frames, "frames per search mode")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenCV worker threads (cv::setNumThreads)")
      ->capture_default_str();
  sub->add_option("--json", o->json, "also write the figures to this file");
  reg.add(sub, [o] { return run_vision(*o); });
}

}  // namespace tissueq::cli
