// The sweep's plan: strict seed lists, scene hashes, one run per (scene,
// method, seed) with its child commands (docs/reproduction.md "Sweep files").
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "tissueq/learning/policy_file.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

namespace {

constexpr std::size_t kMaxSeeds = 100000;
constexpr std::uint64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

SweepError seed_error(std::string_view spec, std::string_view part, const char* what) {
  std::string m = "--seeds: '";
  m += spec;
  m += "': '";
  m += part;
  m += "': ";
  m += what;
  return {m};
}

// A decimal seed 0 .. 2^63-1, digits only.
std::optional<std::uint64_t> seed_of(std::string_view s) {
  if (s.empty() || s.size() > 19) return std::nullopt;
  std::uint64_t v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > kMaxSeed) return std::nullopt;
  return v;
}

}  // namespace

SweepResult<std::vector<std::uint64_t>> parse_seeds(std::string_view spec) {
  std::vector<std::uint64_t> out;
  std::set<std::uint64_t> seen;
  if (spec.empty()) return SweepError{"--seeds: no seed given"};
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string_view part = spec.substr(start, comma - start);
    start = comma + 1;
    const std::size_t dash = part.find('-');
    if (part.empty()) return seed_error(spec, part, "empty part");
    if (dash != std::string_view::npos && part.find('-', dash + 1) != std::string_view::npos)
      return seed_error(spec, part, "one '-' per range, like 1-20");
    const auto a = seed_of(part.substr(0, dash));
    const auto b = dash == std::string_view::npos ? a : seed_of(part.substr(dash + 1));
    if (!a || !b) return seed_error(spec, part, "not a seed or a range a-b of seeds 0..2^63-1");
    if (*b < *a) return seed_error(spec, part, "range ends before it starts");
    if (*b - *a >= kMaxSeeds || out.size() + (*b - *a) >= kMaxSeeds)
      return seed_error(spec, part, "more than 100000 seeds");
    for (std::uint64_t s = *a;; ++s) {
      if (!seen.insert(s).second) return seed_error(spec, part, "a seed given twice");
      out.push_back(s);
      if (s == *b) break;
    }
  }
  return out;
}

SweepResult<std::string> file_hash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return SweepError{file.string() + ": cannot read"};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return SweepError{file.string() + ": read error"};
  return learning::fnv1a64_hex(bytes.str());  // the hash policy.json keeps of its scene
}

const char* method_name(RunMethod m) noexcept {
  switch (m) {
    case RunMethod::qlearning:
      return "qlearning";
    case RunMethod::random:
      return "random";
    case RunMethod::broyden:
      return "broyden";
  }
  return "?";
}

const char* outcome_name(RunOutcome o) noexcept {
  switch (o) {
    case RunOutcome::measured:
      return "measured";
    case RunOutcome::failed:
      return "failed";
    case RunOutcome::missing:
      return "missing";
  }
  return "?";
}

std::string SweepRun::label() const {
  return scene + " " + method_name(method) + " s" + std::to_string(seed);
}

namespace {

SweepRun make_run(const std::string& file, const std::string& stem, const std::string& hash,
                  RunMethod m, std::uint64_t seed, const std::filesystem::path& out) {
  const std::string s = std::to_string(seed);
  SweepRun r{file, stem, hash, m, seed, out / stem / method_name(m) / ("s" + s), {}};
  const std::string test_dir = (r.dir / "test").string();
  if (m == RunMethod::qlearning) {
    const std::string train_dir = (r.dir / "train").string();
    r.steps.push_back({"train", "--scene", file, "--seed", s, "--out", train_dir, "--quiet"});
    r.steps.push_back({"test", "--scene", file, "--policy", train_dir + "/policy.json", "--out",
                       test_dir, "--quiet", "--no-video"});
  } else {
    r.steps.push_back(
        {"baseline", "--scene", file, "--kind", method_name(m), "--seed", s, "--out", test_dir});
  }
  return r;
}

}  // namespace

SweepResult<std::vector<SweepRun>> plan_sweep(const SweepSpec& spec) {
  if (spec.scenes.empty()) return SweepError{"--scenes: no scene given"};
  if (spec.seeds.empty()) return SweepError{"--seeds: no seed given"};
  std::map<std::string, std::string> by_stem;
  std::vector<std::pair<std::string, std::string>> scenes;  // (stem, hash)
  for (const std::string& file : spec.scenes) {
    const std::string stem = std::filesystem::path(file).stem().string();
    if (stem.empty() || stem == "." || stem == "..")
      return SweepError{"--scenes: " + file + ": no file name to name its runs by"};
    const auto [it, fresh] = by_stem.emplace(stem, file);
    if (!fresh)
      return SweepError{"--scenes: " + it->second + " and " + file + " share the name '" + stem +
                        "' (their runs would share " + stem + "/): rename one"};
    auto hash = file_hash(file);
    if (auto* e = std::get_if<SweepError>(&hash)) return SweepError{"--scenes: " + e->message};
    scenes.emplace_back(stem, std::get<std::string>(hash));
  }
  std::vector<SweepRun> runs;
  for (std::size_t i = 0; i < spec.scenes.size(); ++i) {
    for (const std::uint64_t seed : spec.seeds) {
      const auto& [stem, hash] = scenes[i];
      runs.push_back(make_run(spec.scenes[i], stem, hash, RunMethod::qlearning, seed, spec.out));
      if (!spec.baselines) continue;
      for (const RunMethod m : {RunMethod::random, RunMethod::broyden})
        runs.push_back(make_run(spec.scenes[i], stem, hash, m, seed, spec.out));
    }
  }
  return runs;
}

}  // namespace tissueq::system
