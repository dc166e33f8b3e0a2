#include "tuning_options.hpp"

namespace tissueq::cli {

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

}  // namespace tissueq::cli
