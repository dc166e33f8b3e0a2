#include "tuning_options.hpp"

#include "option_checks.hpp"

namespace tissueq::cli {

namespace {

// A number option inside the library's bounds (scene_setup.hpp tuning_bounds),
// `scale` times them (an option in mm of a bound in m: 1e3).
CLI::Validator within(const system::Bounds& b, double scale = 1.0) {
  return number_in(b.lo * scale, b.hi * scale, b.lo_open, b.hi_open);
}

}  // namespace

void add_tuning_options(CLI::App* sub, SessionTuning& t) {
  namespace b = system::tuning_bounds;
  sub->add_option("--error-scale", t.error_scale_px, "learner feature scale, px (tuning)")
      ->check(within(b::kErrorScalePx))
      ->capture_default_str();
  sub->add_option("--lr-gain", t.lr_gain, "learning-rate gain (tuning)")
      ->check(within(b::kLrGain))
      ->capture_default_str();
  sub->add_option("--lr-k", t.lr_k, "learning-rate K of K / (K + n) (tuning)")
      ->check(within(b::kLrK))
      ->capture_default_str();
  sub->add_option("--nlms", t.normalized_step, "normalised TD step 0/1 (tuning)")
      ->check(zero_or_one());
  sub->add_option("--min-area-fraction", t.min_area_fraction, "tracker (tuning)")
      ->check(within(b::kFraction))
      ->capture_default_str();
  sub->add_option("--min-fill-ratio", t.min_fill_ratio, "tracker (tuning)")
      ->check(within(b::kFraction))
      ->capture_default_str();
  sub->add_option("--retreat", t.retreat, "undo a move that hid a TTP 0/1 (tuning)")
      ->check(zero_or_one());
  sub->add_option("--stop-prior", t.stop_prior,
                  "w17 starts at success_reward / (1 - gamma) 0/1 (0: the paper's draw; tuning)")
      ->check(zero_or_one());
  sub->add_option("--action-mask", t.action_mask,
                  "offer only moves the safety limits allow 0/1 (tuning)")
      ->check(zero_or_one());
  sub->add_flag("--full-frames", t.full_frames,
                "render whole frames for the tracker (default: only its search windows)");
  sub->add_option_function<double>(
         "--max-stretch-mm", [&t](double mm) { t.max_stretch_m = mm * 1e-3; },
         "safety stretch cap, mm (tuning; default 16)")
      ->check(within(b::kMaxStretchM, 1e3));
}

}  // namespace tissueq::cli
