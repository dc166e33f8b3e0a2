// `tissueq bench generalise` through the real binary (issue 18, item 2): on
// three generated scenes with short budgets and one seed, every file is
// written with consistent counts; a re-run resumes every run; children that
// fail to run (a --program that exits 3) are counted apart from measured
// failures and exit 1; a folder without scenes is a usage error (exit 2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "../support/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

using tissueq::test::sh;
using tissueq::test::slurp;

class BenchGeneralise : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tissueq_generalise_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TQ_KEEP") == nullptr) fs::remove_all(dir_);
  }
  // Three paper-like scenes with 1 x 30 training actions and 30 test actions.
  fs::path scenes() {
    const fs::path s = dir_ / "scenes";
    EXPECT_EQ(sh(std::string(TISSUEQ_BIN) + " scenes generate --count 3 --seed 11 --out " +
                 s.string() + " > " + (dir_ / "gen.txt").string() + " 2>&1"),
              0);
    for (const auto& f : fs::directory_iterator(s)) {
      if (f.path().extension() != ".yaml") continue;
      const std::string text = std::regex_replace(
          slurp(f.path()), std::regex("training: \\{[^}]*\\}"),
          "training: { episodes: 1, actions_per_episode: 30, gamma: 0.9, success_reward: 0.08 }");
      std::ofstream(f.path()) << text;
    }
    return s;
  }
  int bench(const std::string& args) {
    return sh(std::string(TISSUEQ_BIN) + " bench generalise " + args + " > " +
              (dir_ / "out.txt").string() + " 2> " + (dir_ / "err.txt").string());
  }
  static nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }
  static std::size_t lines(const fs::path& p) {
    const std::string t = slurp(p);
    return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
  }
  fs::path dir_;
};

TEST_F(BenchGeneralise, ThreeScenesOneSeed) {
  const fs::path s = scenes();
  const fs::path out = dir_ / "out";
  ASSERT_EQ(bench("--scenes " + s.string() + " --seeds 1 --jobs 2 --out " + out.string()), 0)
      << slurp(dir_ / "err.txt");
  for (const char* f : {"generalise.json", "generalise.md", "failures.csv", "failures.md",
                        "success_by_initial_error.png", "success_by_obliquity.png"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  for (const char* png : {"success_by_initial_error.png", "success_by_obliquity.png"})
    EXPECT_EQ(slurp(out / png).substr(1, 3), "PNG") << png;
  const auto j = read_json(out / "generalise.json");
  EXPECT_EQ(j["format"], "tissueq-generalise/1");
  EXPECT_EQ(j["scenes"], 3);
  EXPECT_EQ(j["runs"], 9);
  EXPECT_EQ(j["partial"], false);
  ASSERT_EQ(j["methods"].size(), 3u);
  std::size_t not_succeeded = 0;
  for (const auto& m : j["methods"]) {
    EXPECT_EQ(m["runs"], 3) << m["method"];
    EXPECT_EQ(m["measured"], 3) << m["method"];
    EXPECT_EQ(m["failed_to_run"], 0) << m["method"];
    const double lo = m["ci95"][0], hi = m["ci95"][1];
    const double rate = m["success_rate"];
    EXPECT_LE(lo, rate);
    EXPECT_GE(hi, rate);
    std::size_t binned = 0;
    for (const auto& b : m["by_obliquity_deg"]) binned += b["runs"].get<std::size_t>();
    EXPECT_EQ(binned, 3u) << m["method"];
    not_succeeded += 3 - m["successes"].get<std::size_t>();
  }
  EXPECT_EQ(j["not_succeeded"], not_succeeded);
  EXPECT_EQ(lines(out / "failures.csv"), 1 + not_succeeded);  // the header, then one per run
  EXPECT_NE(slurp(out / "generalise.md").find("95 % CI"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(out / "paper-like-s11-0000" / "broyden" / "s1" / "run.json"));

  // A re-run reuses every measured run and writes the same counts.
  ASSERT_EQ(bench("--scenes " + s.string() + " --seeds 1 --out " + out.string()), 0);
  const auto again = read_json(out / "generalise.json");
  EXPECT_EQ(again["resumed"], 9);
  EXPECT_EQ(again["methods"], j["methods"]);
}

TEST_F(BenchGeneralise, FailuresToRunAreCountedApart) {
  const fs::path s = scenes();
  const fs::path fake = dir_ / "fake-tissueq";
  std::ofstream(fake) << "#!/bin/sh\n[ \"$1\" = --version ] && echo 'tissueq 0.1.0 git fake' "
                         "&& exit 0\necho 'cannot do it' >&2\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path out = dir_ / "out";
  EXPECT_EQ(
      bench("--scenes " + s.string() + " --out " + out.string() + " --program " + fake.string()),
      1);
  const auto j = read_json(out / "generalise.json");
  EXPECT_EQ(j["git_revision"], "fake");
  for (const auto& m : j["methods"]) {
    EXPECT_EQ(m["measured"], 0) << m["method"];
    EXPECT_EQ(m["failed_to_run"], 3) << m["method"];
    EXPECT_TRUE(m["success_rate"].is_null());
  }
  const std::string failures = slurp(out / "failures.csv");
  EXPECT_EQ(lines(out / "failures.csv"), 10u);
  EXPECT_NE(failures.find("failed to run"), std::string::npos);
  EXPECT_NE(slurp(out / "failures.md").find("| qlearning | failed to run | 3 |"),
            std::string::npos);
}

TEST_F(BenchGeneralise, FolderWithoutScenesIsAUsageError) {
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(bench("--scenes " + (dir_ / "empty").string() + " --out " + (dir_ / "o").string()), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("no *.yaml scene"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "o" / "generalise.json"));
}

}  // namespace
