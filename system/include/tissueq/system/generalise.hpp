#pragma once
// `tissueq bench generalise` as a library (issue 18, item 2): the sweep's runs
// (system/sweep.hpp: the Q-learner, Broyden's servo and random actions on
// every scene with the same seeds) read back per run with what each test left
// in its summary.json, summarised per method (success rate with its exact 95 %
// Clopper-Pearson interval, median final and true error, actions to success,
// occlusions), binned by initial error and camera obliquity, and every run
// that did not succeed listed with what went wrong. Tables: docs/reproduction.md
// "Generalisation benchmark". Not real-time: everything here allocates and
// reads files. Errors are values (SweepError, one line naming the file).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tissueq/sim/scene.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

struct Interval {
  double lo = 0.0, hi = 1.0;
};

// --scenes of the benchmark: each a scene file, or a folder whose *.yaml
// files (sorted by name) are its scenes. Error naming an entry that is
// neither, or a folder without scenes.
SweepResult<std::vector<std::string>> scene_files(const std::vector<std::string>& entries);

// The git revision `program --version` names ("tissueq 0.1.0 git <rev>"):
// what the records of the runs that binary makes keep. Error naming the
// program when it does not run or prints no revision.
SweepResult<std::string> program_revision(const std::string& program);

// The exact (Clopper-Pearson) two-sided interval of a binomial proportion at
// `confidence` for `successes` of `n` (Boost.Math's inverse regularized
// incomplete beta): [0, 1] when n = 0; lo = 0 when successes = 0, hi = 1 when
// successes = n. successes > n or confidence outside (0, 1) give [0, 1].
Interval clopper_pearson(std::size_t successes, std::size_t n, double confidence = 0.95) noexcept;

// The angle in degrees between the camera's optical axis (position ->
// look_at) and the tissue's normal (+z: the tissue lies in z = 0 and the
// camera looks down on it): 0 straight down, 90 grazing. NaN when the
// position and look_at coincide.
double camera_obliquity_deg(const sim::CameraSpec& camera) noexcept;

// Success counts in bins [edges[i], edges[i+1]) (the last bin also takes
// x = edges.back()); values outside every bin and NaN are not counted.
struct SuccessBin {
  double lo = 0.0, hi = 0.0;
  std::size_t n = 0, successes = 0;
  Interval ci;  // clopper_pearson(successes, n)
};
std::vector<SuccessBin> bin_success(const std::vector<double>& x, const std::vector<bool>& success,
                                    const std::vector<double>& edges);
// lo, lo + width, ... up to the first edge >= hi (at least two edges).
std::vector<double> bin_edges(double lo, double hi, double width);

// The median of `v` (mean of the middle two when even); nullopt when empty.
std::optional<double> median(std::vector<double> v);

// One (scene, method, seed) as the benchmark sees it.
struct GeneraliseRun {
  std::string scene, scene_file;
  RunMethod method = RunMethod::qlearning;
  std::uint64_t seed = 0;
  RunOutcome outcome = RunOutcome::missing;
  std::string failure;  // failed to run: what the sweep recorded
  bool success = false;
  double obliquity_deg = 0.0;
  // From test/summary.json when measured; optional fields are absent in the
  // summaries of binaries older than this benchmark.
  std::optional<double> initial_error_px, true_error_px;
  double final_error_px = 0.0;
  int actions = 0;
  std::optional<int> action_budget, actions_to_success;
  int occluded = 0;
  std::optional<std::uint64_t> stretch_clamps;
  // An occluded run that did not succeed: the tracker's most frequent reason
  // for an invalid TTP in test/test.csv ("merged x402"; the Q-learner's test
  // writes one, the baselines do not).
  std::string invalid_why;
  // "" for a success; else the cause first ("failed to run", "not run",
  // "occluded", "stretch cap", "budget", "stopped early"), then details.
  std::string cause, what_went_wrong;
};

// The runs with their scenes' obliquity and their summaries' fields; the
// causes filled in. Error when a scene file cannot be loaded.
SweepResult<std::vector<GeneraliseRun>> collect_generalise(const std::vector<SweepRun>& runs,
                                                           const std::vector<RunRecord>& records);

struct MethodSummary {
  RunMethod method = RunMethod::qlearning;
  std::size_t runs = 0, measured = 0, failed_to_run = 0, missing = 0, successes = 0;
  Interval ci;  // of successes / measured
  std::optional<double> median_final_error_px, median_true_error_px, median_actions_to_success;
  std::size_t runs_occluded = 0;  // measured runs with any occluded decision
  std::uint64_t occluded_decisions = 0;
  std::size_t runs_stretch_capped = 0;  // measured runs with a stretch clamp
  std::vector<SuccessBin> by_initial_error, by_obliquity;
};

struct GeneraliseBins {
  std::vector<double> initial_error_px = bin_edges(0.0, 100.0, 10.0);
  std::vector<double> obliquity_deg = bin_edges(0.0, 90.0, 10.0);
};

// One summary per method present, in the order qlearning, broyden, random.
std::vector<MethodSummary> summarise_generalise(const std::vector<GeneraliseRun>& runs,
                                                const GeneraliseBins& bins);

struct GeneraliseTables {
  std::string json;          // generalise.json (format "tissueq-generalise/1")
  std::string md;            // generalise.md: the method table, the bins
  std::string failures_csv;  // one row per run that did not succeed
  std::string failures_md;   // the same, and the causes counted per method
};
// `title` heads the markdown ("generalise, scenes-wide, seeds 1").
GeneraliseTables generalise_tables(const std::vector<GeneraliseRun>& runs,
                                   const std::vector<MethodSummary>& summaries,
                                   const std::string& title);

}  // namespace tissueq::system
