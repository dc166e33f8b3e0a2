// The sweep's plan, records and tables (system/sweep.hpp) and the CSV writer:
// strict seed lists, scene-stem collisions, stale records, failed-to-run and
// missing runs kept out of the rates and medians, quoting (issue 15, item 3).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tissueq/system/csv.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::system {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint64_t> seeds(std::string_view spec) {
  auto r = parse_seeds(spec);
  if (auto* e = std::get_if<SweepError>(&r)) ADD_FAILURE() << spec << ": " << e->message;
  return std::get_if<std::vector<std::uint64_t>>(&r) ? std::get<0>(r)
                                                     : std::vector<std::uint64_t>{};
}

std::string seed_error(std::string_view spec) {
  auto r = parse_seeds(spec);
  auto* e = std::get_if<SweepError>(&r);
  return e != nullptr ? e->message : std::string("(accepted)");
}

TEST(SweepSeeds, ListsAndRanges) {
  EXPECT_EQ(seeds("1-3"), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(seeds("1,4,7-9"), (std::vector<std::uint64_t>{1, 4, 7, 8, 9}));
  EXPECT_EQ(seeds("0"), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(seeds("9223372036854775807"), (std::vector<std::uint64_t>{9223372036854775807ULL}));
}

TEST(SweepSeeds, RefusesWhatIsNotAStrictList) {
  EXPECT_EQ(seed_error("1-2x"),
            "--seeds: '1-2x': '1-2x': not a seed or a range a-b of seeds 0..2^63-1");
  EXPECT_EQ(seed_error("2-3-9"), "--seeds: '2-3-9': '2-3-9': one '-' per range, like 1-20");
  for (const char* bad : {"", "x", "1,", ",1", "1,,2", " 1", "1 ", "+1", "-1", "1-", "-",
                          "9223372036854775808", "99999999999999999999", "1.5", "0x10"})
    EXPECT_NE(seed_error(bad), "(accepted)") << "'" << bad << "'";
  EXPECT_NE(seed_error("5-3").find("range ends before it starts"), std::string::npos);
  EXPECT_NE(seed_error("0-100000").find("more than 100000"), std::string::npos);
  EXPECT_NE(seed_error("1-99999,100000,100001").find("more than 100000"), std::string::npos);
  EXPECT_EQ(seed_error("1-100000"), "(accepted)");
  EXPECT_NE(seed_error("1,2,1").find("a seed given twice"), std::string::npos);
  EXPECT_NE(seed_error("1-5,3").find("a seed given twice"), std::string::npos);
}

TEST(CsvWriter, QuotesWhatRfc4180Requires) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  CsvWriter w;
  w.row({"scene", "file"}).row({"c1", "/tmp/a,b/c1.yaml"});
  EXPECT_EQ(w.str(), "scene,file\nc1,\"/tmp/a,b/c1.yaml\"\n");
}

class SweepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_sweep_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& rel, const std::string& text) {
    const fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(SweepFiles, PlanRefusesScenesThatShareAStem) {
  const std::string a = write("a/c1.yaml", "one"), b = write("b/c1.yaml", "two");
  auto r = plan_sweep({{a, b}, {1}, true, dir_ / "out"});
  ASSERT_TRUE(std::holds_alternative<SweepError>(r));
  EXPECT_EQ(std::get<SweepError>(r).message,
            "--scenes: " + a + " and " + b +
                " share the name 'c1' (their runs would share c1/): "
                "rename one");
  auto twice = plan_sweep({{a, a}, {1}, true, dir_ / "out"});
  EXPECT_TRUE(std::holds_alternative<SweepError>(twice));
}

TEST_F(SweepFiles, PlanHasEveryRunWithTheSceneHash) {
  const std::string a = write("c1.yaml", "one"), b = write("c2.yaml", "two");
  auto r = plan_sweep({{a, b}, {1, 2}, true, dir_ / "out"});
  ASSERT_TRUE(std::holds_alternative<std::vector<SweepRun>>(r));
  const auto& runs = std::get<std::vector<SweepRun>>(r);
  ASSERT_EQ(runs.size(), 12u);  // 2 scenes x 2 seeds x 3 methods
  EXPECT_EQ(runs[0].label(), "c1 qlearning s1");
  EXPECT_EQ(runs[0].dir, dir_ / "out" / "c1" / "qlearning" / "s1");
  ASSERT_EQ(runs[0].steps.size(), 2u);
  EXPECT_EQ(runs[0].steps[0][0], "train");
  EXPECT_EQ(runs[1].label(), "c1 random s1");
  EXPECT_NE(runs[0].scene_hash, runs[6].scene_hash);
  EXPECT_EQ(runs[0].scene_hash.rfind("fnv1a64:", 0), 0u);
  write("c1.yaml", "one!");
  auto again = plan_sweep({{a}, {1}, false, dir_ / "out"});
  EXPECT_NE(std::get<std::vector<SweepRun>>(again)[0].scene_hash, runs[0].scene_hash);
  EXPECT_TRUE(std::holds_alternative<SweepError>(
      plan_sweep({{(dir_ / "absent.yaml").string()}, {1}, false, dir_})));
}

SweepRun run_of(const std::string& scene, RunMethod m, std::uint64_t seed, const fs::path& dir) {
  SweepRun r;
  r.scene_file = scene + ".yaml";
  r.scene = scene;
  r.scene_hash = "00000000000000aa";
  r.method = m;
  r.seed = seed;
  r.dir = dir;
  return r;
}

RunRecord measured(bool success, double err, std::optional<double> wall = std::nullopt) {
  RunRecord r;
  r.outcome = RunOutcome::measured;
  r.scene_hash = "00000000000000aa";
  r.git_revision = "abc1234";
  r.success = success;
  r.final_error_px = err;
  r.actions = 20;
  if (success) r.actions_to_success = 9;
  r.train_wall_s = wall;
  return r;
}

TEST_F(SweepFiles, RecordRoundTripsAndMatchesOnlyTheSameHashAndRevision) {
  const SweepRun run = run_of("c1", RunMethod::qlearning, 3, dir_);
  const RunRecord rec = measured(true, 11.5, 7.25);
  write("run.json", record_json(run, rec));
  const auto back = read_record(dir_ / "run.json");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->final_error_px, 11.5);
  EXPECT_EQ(back->actions_to_success, 9);
  EXPECT_EQ(back->train_wall_s, 7.25);
  EXPECT_TRUE(record_matches(run, *back, "abc1234"));
  EXPECT_FALSE(record_matches(run, *back, "def5678"));  // another binary
  SweepRun changed = run;
  changed.scene_hash = "00000000000000bb";
  EXPECT_FALSE(record_matches(changed, *back, "abc1234"));  // the scene changed
  RunRecord failed = rec;
  failed.outcome = RunOutcome::failed;
  EXPECT_FALSE(record_matches(run, failed, "abc1234"));  // failures are redone
  write("run.json", "{\"format\": \"other\"}");
  EXPECT_FALSE(read_record(dir_ / "run.json").has_value());
  EXPECT_FALSE(read_record(dir_ / "absent.json").has_value());
}

TEST_F(SweepFiles, MeasureRunNeedsWholeSummaries) {
  const SweepRun run = run_of("c1", RunMethod::qlearning, 1, dir_);
  EXPECT_EQ(measure_run(run).outcome, RunOutcome::failed);
  write("test/summary.json",
        R"({"partial": false, "success": true, "final_error_px": 10.5, "actions": 12,
            "actions_to_success": 7, "occluded": 2})");
  write("train/summary.json", R"({"partial": true, "wall_s": 3.0})");
  EXPECT_EQ(measure_run(run).failure, "train/summary.json: missing, malformed or partial");
  write("train/summary.json", R"({"partial": false, "wall_s": 3.0})");
  const RunRecord r = measure_run(run);
  ASSERT_EQ(r.outcome, RunOutcome::measured) << r.failure;
  EXPECT_EQ(r.final_error_px, 10.5);
  EXPECT_EQ(r.train_wall_s, 3.0);
  write("test/summary.json", R"({"partial": false, "success": true, "final_error_px": null})");
  EXPECT_EQ(measure_run(run).outcome, RunOutcome::failed);
}

TEST(SweepTables, FailedAndMissingRunsAreCountedApartAndNamed) {
  std::vector<SweepRun> runs;
  std::vector<RunRecord> recs;
  for (std::uint64_t s = 1; s <= 4; ++s) runs.push_back(run_of("c1", RunMethod::qlearning, s, "."));
  recs.push_back(measured(true, 10.0, 5.0));
  recs.push_back(measured(false, 30.0, 6.0));
  RunRecord failed;
  failed.outcome = RunOutcome::failed;
  failed.failure = "train: exit 1: c1.yaml:3: tissue.nodes: bad";
  recs.push_back(failed);
  RunRecord missing;  // interrupted: no record, and a huge partial wall time never enters
  missing.train_wall_s = 999.0;
  recs.push_back(missing);
  const SweepTables t = tabulate_sweep(runs, recs);
  EXPECT_EQ(t.counts.measured, 2u);
  EXPECT_EQ(t.counts.failed, 1u);
  EXPECT_EQ(t.counts.missing, 1u);
  // 1 of the 2 measured, median error of 10 and 30, wall of 5 and 6 only.
  EXPECT_NE(t.csv.find("c1,qlearning,4,2,1,0.500,20.00,28.00,9.0,5.50,6.00,1,1\n"),
            std::string::npos)
      << t.csv;
  EXPECT_NE(t.md.find("| c1 | qlearning | 1/2 (50 %) | 20.0 | 28.0 | 9 | 5.5 / 6.0 | 1 | 1 |"),
            std::string::npos)
      << t.md;
  EXPECT_NE(t.md.find("- c1 qlearning s3: train: exit 1: c1.yaml:3: tissue.nodes: bad "
                      "(c1/qlearning/s3/log.txt)"),
            std::string::npos)
      << t.md;
  EXPECT_NE(t.md.find("MISSING** (the sweep stopped before they finished; not in the rates or "
                      "medians): c1 qlearning s4"),
            std::string::npos)
      << t.md;
}

TEST(SweepTables, AllFailedShowsNoRateAndACommaPathStaysOneField) {
  std::vector<SweepRun> runs{run_of("c1", RunMethod::random, 1, ".")};
  runs[0].scene_file = "/tmp/a,b/c1.yaml";
  RunRecord failed;
  failed.outcome = RunOutcome::failed;
  failed.failure = "baseline: exit 1: bad, \"very\" bad";
  const SweepTables t = tabulate_sweep(runs, {failed});
  EXPECT_NE(t.md.find("| c1 | random | - | - | - | - | - | 1 | 0 |"), std::string::npos) << t.md;
  EXPECT_NE(t.csv.find("c1,random,1,0,0,,,,,,,1,0\n"), std::string::npos) << t.csv;
  EXPECT_NE(t.runs_csv.find("c1,\"/tmp/a,b/c1.yaml\",random,1,failed,0,,,,,,,"
                            "\"baseline: exit 1: bad, \"\"very\"\" bad\"\n"),
            std::string::npos)
      << t.runs_csv;
}

}  // namespace
}  // namespace tissueq::system
