#include "sim_session.hpp"

#include <cmath>
#include <stdexcept>

#include "tissueq/sim/desired.hpp"

namespace tissueq::cli {

namespace {

// Safety defaults around the graspers' rest points: at most this far from
// rest (a cap on tissue strain), inside the scene's workspace box.
constexpr double kMaxStretchM = 0.016;
constexpr double kErrorScalePx = 50.0;
// K of the learning rate's K / (K + n): 1000 makes the rate fall to a third
// of its start over the 2000 actions (3000: to 60 %). Late in training most
// moves are greedy, both graspers' moves are chosen from the same error, and
// a high rate lets the positive TD targets pile credit onto whichever grasper
// greedy moved. Chosen among 3000, 1000, 500 on seeds 1-20 (79, 77 of 80 for
// 1000, 500; docs/reproduction.md, "Learning-rate K").
constexpr double kLearningRateK = 1000.0;
constexpr double kMinAreaFraction = 0.45;
constexpr double kMinFillRatio = 0.5;

// The tracker is told where the TTPs are in the first image, as a surgeon
// would click them: the rest configuration's true projections.
vision::TrackerConfig tracker_config(const std::array<rt::Pixel, rt::kTtps>& at,
                                     const SessionTuning& t) {
  vision::TrackerConfig cfg;
  // The camera looks at the sheet obliquely: a TTP far from it (c2's TTP 2)
  // images as a blob of about half the usual area and less round, which the
  // tracker's defaults (0.75, 0.8) flagged as hidden in 1984 of 2010 views of
  // c2 seed 1 (learning halted all run). At 0.45 / 0.5: 145 views, success.
  // A half-covered disc's centroid is off by at most 0.42 r, about 2 px here.
  cfg.assign.min_area_fraction = kMinAreaFraction;
  cfg.assign.min_fill_fraction = kMinFillRatio;
  if (t.min_area_fraction > 0) cfg.assign.min_area_fraction = t.min_area_fraction;
  if (t.min_fill_ratio > 0) cfg.assign.min_fill_fraction = t.min_fill_ratio;
  cfg.assign.has_initial = true;
  cfg.assign.initial_px = at;
  return cfg;
}

// The pixels the tracker's next track() reads: its search rects grown by the
// blur's reach (cv::GaussianBlur on a sub-matrix reads the parent image up to
// kernel / 2 outside the rect), plus one pixel of margin (the renderer clips
// them to the image). 0 (render the whole frame) while the tracker searches
// the whole frame anyway (no tracks yet, after a reset, or kFullFrame mode).
int render_regions(const vision::TtpTracker& tracker, int width, int height,
                   std::array<sim::PixelRect, sim::kMaxRenderRegions>& out) noexcept {
  std::array<vision::SearchRect, 2> rects{};
  const int n = tracker.plan_search(rects);
  const int grow = tracker.config().blur_kernel / 2 + 1;
  static_assert(sim::kMaxRenderRegions >= 2, "the tracker searches up to two rects");
  for (int k = 0; k < n; ++k) {
    const vision::SearchRect& r = rects[static_cast<std::size_t>(k)];
    if (r.x - grow <= 0 && r.y - grow <= 0 && r.x + r.width + grow >= width &&
        r.y + r.height + grow >= height)
      return 0;
    out[static_cast<std::size_t>(k)] = {r.x - grow, r.y - grow, r.width + 2 * grow,
                                        r.height + 2 * grow};
  }
  return n;
}

}  // namespace

void add_tuning_options(CLI::App* sub, SessionTuning& t) {
  sub->add_option("--error-scale", t.error_scale_px, "learner feature scale, px (tuning)");
  sub->add_option("--lr-gain", t.lr_gain, "learning-rate gain (tuning)");
  sub->add_option("--lr-k", t.lr_k, "learning-rate K of K / (K + n) (tuning)");
  sub->add_option("--nlms", t.normalized_step, "normalised TD step 0/1 (tuning)");
  sub->add_option("--min-area-fraction", t.min_area_fraction, "tracker (tuning)");
  sub->add_option("--min-fill-ratio", t.min_fill_ratio, "tracker (tuning)");
  sub->add_option("--retreat", t.retreat, "undo a move that hid a TTP 0/1 (tuning)");
  sub->add_option("--stop-prior", t.stop_prior,
                  "w17 starts at success_reward / (1 - gamma) 0/1 (0: the paper's draw; tuning)");
  sub->add_option("--action-mask", t.action_mask,
                  "offer only moves the safety limits allow 0/1 (tuning)");
  sub->add_flag("--full-frames", t.full_frames,
                "render whole frames for the tracker (default: only its search windows)");
  sub->add_option_function<double>(
      "--max-stretch-mm", [&t](double mm) { t.max_stretch_m = mm * 1e-3; },
      "safety stretch cap, mm (tuning)");
}

SimSession::SimSession(const sim::Scene& scene, const SessionTuning& tuning)
    : scene_(scene),
      tuning_(tuning),
      plant_(scene_),
      arm_(plant_, clock_),
      camera_(plant_, clock_) {
  if (!camera_.renderer().ok()) {
    throw std::runtime_error(scene_.source + ": cannot create the OSMesa off-screen context");
  }
  idps_ = sim::desired_pixels(scene_);
  plant_.reset();
  for (int t = 0; t < rt::kTtps; ++t) {
    const sim::Pixel p = camera_.renderer().ttp_pixel(plant_.tissue(), t);
    initial_ttp_px_[static_cast<std::size_t>(t)] = p;
  }
  tracker_ = std::make_unique<vision::TtpTracker>(tracker_config(initial_ttp_px_, tuning_));
  const int w = camera_.width();
  const int h = camera_.height();
  if (!tracker_->configure(w, h).is_ok()) {
    throw std::runtime_error(scene_.source + ": tracker: " + tracker_->last_error());
  }
  pixels_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3U, 0);
  frame_.data = pixels_.data();
  frame_.width = w;
  frame_.height = h;
  frame_.capacity = pixels_.size();
  if (!arm_.enable().is_ok())
    throw std::runtime_error(scene_.source + ": sim arm refused to enable");
}

std::array<hal::Vec2, rt::kGraspers> SimSession::home() const noexcept {
  return {plant_.tissue().grasper_home(0), plant_.tissue().grasper_home(1)};
}

rt::Status SimSession::begin_episode(int, control::GrasperTargets& start) noexcept {
  plant_.reset();
  tracker_->reset();
  start = home();
  pending_ = false;
  return rt::Status::ok();
}

void SimSession::request_observation(std::int64_t) noexcept {
  pending_ = true;
}

rt::Status SimSession::advance(std::int64_t dt_ns) noexcept {
  if (pending_) {
    pending_ = false;
    hal::FrameInfo info;
    rt::Observation obs;
    std::array<sim::PixelRect, sim::kMaxRenderRegions> regions{};
    const int n = sink_ || tuning_.full_frames
                      ? 0
                      : render_regions(*tracker_, frame_.width, frame_.height, regions);
    if (camera_.grab_regions(frame_, info, regions, n).is_ok()) {
      ++frames_;
      if (n > 0) ++region_frames_;
      if (!tracker_->track(frame_, info, obs).is_ok()) ++tracker_errors_;
      mailbox_.publish(obs);
      if (sink_) sink_(frame_, obs);
    }
    // A failed grab publishes nothing: the controller's watchdog sees it.
  }
  return plant_.advance(dt_ns);
}

control::ControllerConfig SimSession::controller_config(bool train) const {
  control::ControllerConfig c;
  c.train = train;
  c.episodes = scene_.training.episodes;
  c.actions_per_episode = scene_.training.actions_per_episode;
  c.test_actions = scene_.training.actions_per_episode;
  c.step_m = scene_.actions.step_m;
  c.move_s = scene_.actions.move_s;
  c.settle_s = scene_.actions.settle_s;
  c.idp_px = idps_;
  c.initial_ttp_px = initial_ttp_px_;
  const double period_s = static_cast<double>(plant_.step_ns()) * 1e-9;
  c.shaper = control::limits_for_move(c.step_m, c.move_s, period_s);
  c.observation_timeout_ns = 1'000'000'000;
  c.retreat_on_occlusion = tuning_.retreat > 0;  // measured worse on c1: off by default
  // On by default: a move the stretch cap or workspace would refuse is neither
  // chosen nor valued (docs/reproduction.md, "Move mask").
  c.mask_refused_moves = tuning_.action_mask != 0;
  return c;
}

control::SafetyLimits SimSession::safety_limits() const {
  control::SafetyLimits l;
  const auto rest = home();
  for (int k = 0; k < rt::kGraspers; ++k) {
    l.rest[static_cast<std::size_t>(k)] = rest[static_cast<std::size_t>(k)];
    l.workspace[static_cast<std::size_t>(k)].min = {scene_.workspace.min_m[0],
                                                    scene_.workspace.min_m[1]};
    l.workspace[static_cast<std::size_t>(k)].max = {scene_.workspace.max_m[0],
                                                    scene_.workspace.max_m[1]};
  }
  l.max_stretch_m = tuning_.max_stretch_m > 0 ? tuning_.max_stretch_m : kMaxStretchM;
  const auto c = controller_config(true);
  l.max_step_m = 1.5 * c.shaper.max_speed_m_s * c.shaper.period_s;
  return l;
}

learning::LearnerConfig learner_config_for(const sim::Scene& scene, std::uint64_t seed,
                                           const SessionTuning& tuning) {
  learning::LearnerConfig cfg;
  // The plant's TTPs move 1-3 px per 1 mm action and start 20-65 px from
  // their IDPs: errors are scaled by 50 px (the toy plant's 200 px left the
  // weights' random start dominating), and the normalised step keeps the
  // larger errors met while exploring from diverging (docs/reproduction.md).
  cfg.features.error_scale_px = kErrorScalePx;
  if (tuning.error_scale_px > 0) cfg.features.error_scale_px = tuning.error_scale_px;
  cfg.learning_rate.k = kLearningRateK;
  if (tuning.lr_gain > 0) cfg.learning_rate.gain = tuning.lr_gain;
  if (tuning.lr_k > 0) cfg.learning_rate.k = tuning.lr_k;
  cfg.normalized_step = tuning.normalized_step != 0;
  cfg.seed = seed;
  cfg.gamma = scene.training.gamma;
  cfg.features.success_reward = scene.training.success_reward;
  // The stop feature's weight starts at the value of staying at the success
  // threshold forever: drawn at random (the paper), it was never trained in the
  // failing runs (no "both still" inside the success region while exploring),
  // and a w_17 below the moves' Q near the goal never stops (reproduction.md).
  if (tuning.stop_prior != 0)
    cfg.stop_weight_init = cfg.features.success_reward / (1.0 - cfg.gamma);
  cfg.set_budget(scene.training.episodes, scene.training.actions_per_episode);
  if (const char* bad = cfg.validate()) {
    throw std::runtime_error(scene.source + ": training: " + bad);
  }
  return cfg;
}

}  // namespace tissueq::cli
