// policy.json: round trip, and each corruption rejected with one clear line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tissueq/learning/policy_file.hpp"

using namespace tissueq::learning;
using nlohmann::json;

namespace {

Policy sample() {
  Policy p;
  for (int i = 0; i < kFeatures; ++i) p.weights(i) = 0.1 * (i - 8) + 1e-13 * i;
  p.features.error_scale_px = 200;
  p.features.success_reward = 0.08;
  p.gamma = 0.9;
  p.training = {"c1", 18446744073709551615ULL, 10, 200, "8bc56d8"};
  return p;
}

// Re-signs an edited body so that only the intended defect remains.
std::string signed_text(json j) {
  j.erase("checksum");
  j["checksum"] = fnv1a64_hex(j.dump());
  return j.dump(2);
}

std::string error_of(const std::string& text) {
  try {
    policy_from_json(text, "p.json");
  } catch (const PolicyError& e) {
    return e.what();
  }
  return "";
}

json sample_json() {
  return json::parse(policy_to_json(sample()));
}

}  // namespace

TEST(PolicyFile, RoundTripIsExactThroughAFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tq_policy_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "policy.json";
  save_policy(path, sample());
  const Policy back = load_policy(path);
  EXPECT_EQ(back.weights, sample().weights);  // bit for bit
  EXPECT_EQ(back.features.error_scale_px, 200.0);
  EXPECT_EQ(back.features.success_reward, 0.08);
  EXPECT_EQ(back.gamma, 0.9);
  EXPECT_EQ(back.training.scene, "c1");
  EXPECT_EQ(back.training.seed, 18446744073709551615ULL);
  EXPECT_EQ(back.training.episodes, 10);
  EXPECT_EQ(back.training.actions_per_episode, 200);
  EXPECT_EQ(back.training.git_revision, "8bc56d8");
  // No temporary file left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(PolicyFile, WhitespaceDoesNotMatterToTheChecksum) {
  const std::string compact = sample_json().dump();
  EXPECT_EQ(policy_from_json(compact, "p.json").weights, sample().weights);
}

TEST(PolicyFile, RejectsEachCorruptionWithOneLine) {
  struct Case {
    const char* what;
    std::string text;
    std::string expect;
  };
  std::vector<Case> cases;
  {
    json j = sample_json();
    j["format_version"] = 2;
    cases.push_back({"version", signed_text(j),
                     "p.json: format_version: 2 is not supported (this build reads 1)"});
  }
  {
    json j = sample_json();
    j["weights"].erase(16);
    cases.push_back({"count", signed_text(j), "p.json: weights: expected 17 numbers, found 16"});
  }
  {
    json j = sample_json();
    j["weights"].push_back(1.0);
    cases.push_back({"count+", signed_text(j), "p.json: weights: expected 17 numbers, found 18"});
  }
  {
    json j = sample_json();
    j["weights"][3] = nullptr;  // how nlohmann writes NaN
    cases.push_back(
        {"nan", signed_text(j),
         "p.json: weights[3]: not a number (NaN or infinite values are written as null)"});
  }
  {
    std::string t = sample_json().dump();
    const auto at = t.find("\"weights\":[") + 11;
    t.insert(at, "1e999,");  // an infinite literal: nlohmann refuses it while parsing
    cases.push_back(
        {"inf", t,
         "p.json: json: not valid JSON: [json.exception.out_of_range.406] number overflow"});
  }
  {
    json j = sample_json();
    j["weights"][5] = 0.123;  // edited, checksum left as it was
    cases.push_back({"checksum", j.dump(), "p.json: checksum: mismatch"});
  }
  {
    json j = sample_json();
    j["feature_set"] = "paper16";
    cases.push_back({"features", signed_text(j),
                     "p.json: feature_set: 'paper16' is unknown (this build has 'paper17')"});
  }
  {
    json j = sample_json();
    j["action_set"] = "grid9";
    cases.push_back({"actions", signed_text(j),
                     "p.json: action_set: 'grid9' is unknown (this build has 'grid25')"});
  }
  {
    json j = sample_json();
    j.erase("checksum");
    cases.push_back({"no checksum", j.dump(), "p.json: checksum: missing"});
  }
  {
    json j = sample_json();
    j["error_scale_px"] = -1.0;
    cases.push_back(
        {"scale", signed_text(j), "p.json: success_reward/error_scale_px: must be positive"});
  }
  {
    json j = sample_json();
    j["training"].erase("seed");
    cases.push_back({"training", signed_text(j), "p.json: seed: missing"});
  }
  cases.push_back({"not json", "{\"weights\": [1, 2", "p.json: json: not valid JSON"});
  cases.push_back({"array", "[1, 2, 3]", "p.json: json: not a JSON object"});
  {
    json j = sample_json();
    j["format"] = "other";
    cases.push_back({"format", signed_text(j), "p.json: format: 'other' is not a tissueq policy"});
  }
  for (const Case& c : cases) {
    const std::string err = error_of(c.text);
    EXPECT_EQ(err.rfind(c.expect, 0), 0u) << c.what << ": got '" << err << "'";
    EXPECT_EQ(err.find('\n'), std::string::npos) << c.what;
  }
}

TEST(PolicyFile, RefusesToWriteNonFiniteWeightsAndReportsMissingFiles) {
  Policy p = sample();
  p.weights(2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(policy_to_json(p), PolicyError);
  try {
    load_policy("/nonexistent/dir/policy.json");
    FAIL();
  } catch (const PolicyError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/policy.json: cannot be read"),
              std::string::npos);
  }
  EXPECT_THROW(save_policy("/nonexistent/dir/policy.json", sample()), PolicyError);
}

TEST(PolicyFile, ATrainedLearnerSurvivesTheRoundTripAndActsTheSame) {
  LearnerConfig cfg;
  cfg.features.error_scale_px = 150;
  cfg.seed = 5;
  QLearner trained(cfg);
  State s;
  s.t = {Eigen::Vector2d(100, 120), Eigen::Vector2d(300, 200)};
  s.d = {Eigen::Vector2d(130, 100), Eigen::Vector2d(280, 230)};
  for (int i = 0; i < 50; ++i) trained.update(s, i % kActions, 0.05, s, true);
  const Policy p =
      policy_from_json(policy_to_json(policy_of(trained, {"toy", 5, 10, 200, "x"})), "p");
  EXPECT_EQ(p.features.error_scale_px, 150.0);
  QLearner loaded(config_for(p));
  ASSERT_TRUE(loaded.configured());
  loaded.set_weights(p.weights);
  loaded.set_mode(Mode::kGreedyTest);
  EXPECT_EQ(loaded.weights(), trained.weights());
  for (int a = 0; a < kActions; ++a) EXPECT_EQ(loaded.q(s, a), trained.q(s, a));
  EXPECT_EQ(loaded.greedy(s), trained.greedy(s));
}

// Issue 15: nlohmann-json keeps the last of two equal keys; a policy with a
// key given twice is refused, naming it, and /dev/zero is refused at the cap.
TEST(PolicyFile, DuplicateKeysAndEndlessFilesAreRefused) {
  const std::string text = policy_to_json(sample());
  std::string twice = text;
  twice.insert(twice.find("\"gamma\""), "\"gamma\": 0.5,\n  ");
  EXPECT_EQ(error_of(twice), "p.json: gamma: duplicate key");
  std::string nested = text;
  nested.insert(nested.find("\"seed\""), "\"seed\": 3,\n    ");
  EXPECT_EQ(error_of(nested), "p.json: training.seed: duplicate key");
  EXPECT_EQ(error_of(text), "");
  try {
    load_policy("/dev/zero");
    FAIL();
  } catch (const PolicyError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: larger than the 4 MiB cap"), std::string::npos)
        << e.what();
  }
}
