#pragma once
// policy.json: a trained policy (the 17 weights) with what is needed to use it
// the same way it was trained. Not core (target tissueq::learning_io): it wraps
// nlohmann-json and the file system and reports errors as PolicyError, a
// std::runtime_error whose what() is one line "<source>: <field>: <what>".
//
// Format (version 1), keys in any order:
//   {
//     "format": "tissueq-policy", "format_version": 1,
//     "feature_set": "paper17",   // features.hpp's f_1..f_17 in that order
//     "action_set": "grid25",     // types.hpp's a = 5 m1 + m2 numbering
//     "weights": [17 numbers],
//     "success_reward": 0.08, "error_scale_px": 200, "gamma": 0.9,
//     "training": {"scene": "c1", "seed": 1, "episodes": 10,
//                  "actions_per_episode": 200, "git_revision": "abc123",
//                  "image_width": 640, "image_height": 480},  // image_*: optional
//     "checksum": "fnv1a64:0123456789abcdef"
//   }
// The checksum is FNV-1a (64 bit) of the compact, key-sorted JSON text of the
// object without "checksum" (so whitespace does not matter, any edited value
// does). It detects corruption and hand edits, not malice.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "tissueq/learning/features.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/learning/types.hpp"

namespace tissueq::learning {

inline constexpr int kPolicyFormatVersion = 1;
inline constexpr std::string_view kPolicyFormat = "tissueq-policy";
inline constexpr std::string_view kFeatureSetId = "paper17";
inline constexpr std::string_view kActionSetId = "grid25";

struct PolicyTraining {
  std::string scene;
  std::uint64_t seed = 0;
  int episodes = 0;
  int actions_per_episode = 0;
  std::string git_revision;
  int image_width = 0;  // camera resolution of the training frames; 0: unknown
  int image_height = 0;
};

struct Policy {
  Weights weights = Weights::Zero();
  FeatureConfig features{};  // success_reward and error_scale_px used in training
  double gamma = 0.9;
  PolicyTraining training{};
};

struct PolicyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The file's text (pretty-printed JSON with its checksum). Throws PolicyError if
// a weight or threshold is not finite (such a policy must not be written).
std::string policy_to_json(const Policy& p);

// Parses and checks text; `source` names it in messages (a path). Rejects, with
// one line: not JSON, wrong format or version, unknown feature or action set,
// wrong weight count, NaN/infinite/non-numeric weights, bad thresholds, a
// missing field, checksum mismatch, a key given twice in one object
// ("<source>: training.seed: duplicate key"; nlohmann-json would keep the
// last). Throws PolicyError.
Policy policy_from_json(std::string_view text, const std::string& source);

// Writes atomically: "<path>.tmp.<pid>" in the same folder, fsync, rename.
// Throws PolicyError naming the path and the OS error.
void save_policy(const std::filesystem::path& path, const Policy& p);

// Reads and checks path (policy_from_json), at most rt::kMaxInputFileBytes
// (4 MiB: "<path>: larger than the 4 MiB cap", so /dev/zero fails at once).
// Throws PolicyError.
Policy load_policy(const std::filesystem::path& path);

// The policy of a trained learner: its weights, feature configuration and gamma.
Policy policy_of(const QLearner& learner, const PolicyTraining& training);

// A learner configuration that evaluates `p` as it was trained (features and
// gamma from p, the rest from base); load p.weights with QLearner::set_weights.
LearnerConfig config_for(const Policy& p, LearnerConfig base = LearnerConfig{});

// FNV-1a 64 of bytes, as "fnv1a64:" + 16 lower-case hex digits.
std::string fnv1a64_hex(std::string_view bytes);

}  // namespace tissueq::learning
