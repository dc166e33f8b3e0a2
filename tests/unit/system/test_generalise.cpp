// The generalisation benchmark's library (system/generalise.hpp): the exact
// Clopper-Pearson interval against known values and its defining binomial
// tails, the camera's obliquity, success per bin, medians, scene folders, and
// the causes of runs that did not succeed (issue 18, item 2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tissueq/system/generalise.hpp"

namespace tissueq::system {
namespace {

namespace fs = std::filesystem;

// P(X >= k) and P(X <= k) for X ~ Binomial(n, p), summed term by term.
double binom_pmf(int k, int n, double p) {
  return std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                  k * std::log(p) + (n - k) * std::log1p(-p));
}
double tail_at_least(int k, int n, double p) {
  double s = 0;
  for (int i = k; i <= n; ++i) s += binom_pmf(i, n, p);
  return s;
}
double tail_at_most(int k, int n, double p) {
  double s = 0;
  for (int i = 0; i <= k; ++i) s += binom_pmf(i, n, p);
  return s;
}

TEST(ClopperPearson, KnownValues) {
  const Interval a = clopper_pearson(0, 10);
  EXPECT_EQ(a.lo, 0.0);
  EXPECT_NEAR(a.hi, 0.3085, 1e-4);
  EXPECT_NEAR(a.hi, 1.0 - std::pow(0.025, 0.1), 1e-12);  // closed form for k = 0
  const Interval b = clopper_pearson(5, 10);
  EXPECT_NEAR(b.lo, 0.1871, 1e-4);
  EXPECT_NEAR(b.hi, 0.8129, 1e-4);
  const Interval c = clopper_pearson(200, 200);
  EXPECT_NEAR(c.lo, 0.9817, 1e-4);
  EXPECT_NEAR(c.lo, std::pow(0.025, 1.0 / 200), 1e-12);  // closed form for k = n
  EXPECT_EQ(c.hi, 1.0);
}

TEST(ClopperPearson, EndsMeetTheirBinomialTails) {
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{1, 10}, {79, 80}, {37, 200}}) {
    const Interval ci = clopper_pearson(static_cast<std::size_t>(k), static_cast<std::size_t>(n));
    EXPECT_NEAR(tail_at_least(k, n, ci.lo), 0.025, 1e-9) << k << "/" << n;
    EXPECT_NEAR(tail_at_most(k, n, ci.hi), 0.025, 1e-9) << k << "/" << n;
    EXPECT_LT(ci.lo, static_cast<double>(k) / n);
    EXPECT_GT(ci.hi, static_cast<double>(k) / n);
  }
  const Interval ninety = clopper_pearson(5, 10, 0.90);
  EXPECT_GT(ninety.lo, clopper_pearson(5, 10).lo);  // narrower at a lower confidence
}

TEST(ClopperPearson, DegenerateInputsGiveTheWholeRange) {
  for (const Interval ci : {clopper_pearson(0, 0), clopper_pearson(3, 2),
                            clopper_pearson(1, 2, 1.0), clopper_pearson(1, 2, 0.0)}) {
    EXPECT_EQ(ci.lo, 0.0);
    EXPECT_EQ(ci.hi, 1.0);
  }
}

TEST(Obliquity, AngleBetweenOpticalAxisAndTissueNormal) {
  sim::CameraSpec c;
  c.look_at_m = {0.0, 0.0, 0.0};
  c.position_m = {0.0, 0.0, 0.2};
  EXPECT_NEAR(camera_obliquity_deg(c), 0.0, 1e-9);
  c.position_m = {0.1, 0.0, 0.1};
  EXPECT_NEAR(camera_obliquity_deg(c), 45.0, 1e-9);
  c.position_m = {0.0, -0.1, 0.1 * std::sqrt(3.0)};
  EXPECT_NEAR(camera_obliquity_deg(c), 30.0, 1e-9);
  c.position_m = {0.1, 0.0, 0.0};
  EXPECT_NEAR(camera_obliquity_deg(c), 90.0, 1e-9);
  c.position_m = c.look_at_m;
  EXPECT_TRUE(std::isnan(camera_obliquity_deg(c)));
  // A generated scene's camera: elevation 36.38 deg above the tissue plane.
  c.position_m = {-0.05830, 0.01659, 0.07254};
  c.look_at_m = {0.02956, 0.06104, 0.0};
  EXPECT_NEAR(camera_obliquity_deg(c), 90.0 - 36.38, 0.05);
}

TEST(Binning, EdgesAndCounts) {
  EXPECT_EQ(bin_edges(0, 30, 10), (std::vector<double>{0, 10, 20, 30}));
  EXPECT_EQ(bin_edges(0, 25, 10), (std::vector<double>{0, 10, 20, 30}));
  const std::vector<double> x{-1, 0, 5, 9.99, 10, 20, 30, 31, std::nan("")};
  const std::vector<bool> ok{true, true, false, true, true, false, true, true, true};
  const auto bins = bin_success(x, ok, {0, 10, 20, 30});
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].n, 3u);  // 0, 5, 9.99 (-1 is outside)
  EXPECT_EQ(bins[0].successes, 2u);
  EXPECT_EQ(bins[1].n, 1u);  // 10
  EXPECT_EQ(bins[1].successes, 1u);
  EXPECT_EQ(bins[2].n, 2u);  // 20 and the last edge 30 (31 and NaN are outside)
  EXPECT_EQ(bins[2].successes, 1u);
  EXPECT_NEAR(bins[2].ci.lo, clopper_pearson(1, 2).lo, 1e-15);
}

TEST(Median, OddEvenEmpty) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_FALSE(median({}).has_value());
}

struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("tissueq-generalise-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
};

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(SceneFiles, FoldersGiveTheirSortedYamlFiles) {
  TempDir t;
  write(t.dir / "set" / "b.yaml", "x");
  write(t.dir / "set" / "a.yaml", "x");
  write(t.dir / "set" / "scenes.csv", "x");
  write(t.dir / "empty" / "notes.txt", "x");
  const auto ok = scene_files({(t.dir / "set").string(), (t.dir / "set" / "b.yaml").string()});
  ASSERT_TRUE(std::holds_alternative<std::vector<std::string>>(ok));
  const auto& files = std::get<0>(ok);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.yaml");
  EXPECT_EQ(fs::path(files[1]).filename(), "b.yaml");
  const auto empty = scene_files({(t.dir / "empty").string()});
  ASSERT_TRUE(std::holds_alternative<SweepError>(empty));
  EXPECT_NE(std::get<SweepError>(empty).message.find("no *.yaml"), std::string::npos);
  const auto none = scene_files({(t.dir / "absent").string()});
  ASSERT_TRUE(std::holds_alternative<SweepError>(none));
  EXPECT_NE(std::get<SweepError>(none).message.find("neither"), std::string::npos);
}

TEST(Collect, CausesAndSummaries) {
  TempDir t;
  const std::string scene = std::string(TISSUEQ_SCENES_DIR) + "/c1.yaml";
  std::vector<SweepRun> runs;
  std::vector<RunRecord> recs;
  auto add = [&](RunMethod m, RunOutcome o, bool success, int occluded, int clamps, int actions) {
    SweepRun r;
    r.scene_file = scene;
    r.scene = "c1";
    r.method = m;
    r.seed = runs.size();
    r.dir = t.dir / ("r" + std::to_string(runs.size()));
    write(r.dir / "test" / "summary.json",
          "{\"initial_error_px\": 42.0, \"true_final_error_px\": 7.5, \"action_budget\": 200, "
          "\"stretch_clamps\": " +
              std::to_string(clamps) + "}");
    RunRecord rec;
    rec.outcome = o;
    rec.success = success;
    rec.final_error_px = success ? 6.0 : 30.0;
    rec.actions = actions;
    if (success) rec.actions_to_success = actions;
    rec.occluded = occluded;
    if (o == RunOutcome::failed) rec.failure = "train: exit 1: boom";
    runs.push_back(r);
    recs.push_back(rec);
  };
  add(RunMethod::qlearning, RunOutcome::measured, true, 0, 0, 20);
  add(RunMethod::qlearning, RunOutcome::measured, false, 3, 5, 200);
  add(RunMethod::qlearning, RunOutcome::failed, false, 0, 0, 0);
  add(RunMethod::broyden, RunOutcome::measured, false, 0, 4, 50);
  add(RunMethod::random, RunOutcome::measured, false, 0, 0, 200);
  add(RunMethod::random, RunOutcome::missing, false, 0, 0, 0);
  write(
      runs[1].dir / "test" / "test.csv",
      "episode,action,ttp1_why,ttp2_why\n0,0,merged,merged\n0,1,valid,missing\n0,2,merged,valid\n");
  const auto got = collect_generalise(runs, recs);
  ASSERT_TRUE(std::holds_alternative<std::vector<GeneraliseRun>>(got));
  const auto& g = std::get<0>(got);
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0].cause, "");
  EXPECT_EQ(g[1].cause, "occluded");
  EXPECT_NE(g[1].what_went_wrong.find("final error 30.0 px (true 7.5 px)"), std::string::npos);
  EXPECT_EQ(g[1].invalid_why, "merged x3");
  EXPECT_NE(g[1].what_went_wrong.find("(tracker: merged x3)"), std::string::npos);
  EXPECT_EQ(g[2].cause, "failed to run");
  EXPECT_EQ(g[2].what_went_wrong, "train: exit 1: boom");
  EXPECT_EQ(g[3].cause, "stretch cap");
  EXPECT_EQ(g[4].cause, "budget");
  EXPECT_EQ(g[5].cause, "not run");
  EXPECT_GT(g[0].obliquity_deg, 0.0);

  const auto sums = summarise_generalise(g, GeneraliseBins{});
  ASSERT_EQ(sums.size(), 3u);
  EXPECT_EQ(sums[0].method, RunMethod::qlearning);
  EXPECT_EQ(sums[0].runs, 3u);
  EXPECT_EQ(sums[0].measured, 2u);  // the run that failed to run is counted apart
  EXPECT_EQ(sums[0].failed_to_run, 1u);
  EXPECT_EQ(sums[0].successes, 1u);
  EXPECT_EQ(sums[0].runs_occluded, 1u);
  EXPECT_EQ(sums[0].runs_stretch_capped, 1u);
  EXPECT_EQ(sums[0].median_final_error_px, 18.0);
  EXPECT_EQ(sums[0].median_actions_to_success, 20.0);
  EXPECT_EQ(sums[0].by_initial_error[4].n, 2u);  // 42 px: the 40-50 bin
  EXPECT_EQ(sums[1].method, RunMethod::broyden);
  EXPECT_EQ(sums[2].missing, 1u);

  const auto tables = generalise_tables(g, sums, "test set");
  EXPECT_NE(tables.md.find("| qlearning | 3 | 1/2 (50.0 %) |"), std::string::npos) << tables.md;
  // Header plus the five runs that did not succeed.
  EXPECT_EQ(std::count(tables.failures_csv.begin(), tables.failures_csv.end(), '\n'), 6);
  EXPECT_NE(tables.failures_md.find("| qlearning | failed to run | 1 |"), std::string::npos);
}

}  // namespace
}  // namespace tissueq::system
