// The generalisation benchmark's runs: the sweep's records joined with their
// scenes' obliquity and their test summaries' fields, the cause of each run
// that did not succeed, and the per-method summaries.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tissueq/system/generalise.hpp"
#include "tissueq/system/scene_loader.hpp"

namespace tissueq::system {

namespace {

using nlohmann::json;

// The fields only test/summary.json holds (the record keeps the rest).
void read_summary_extras(const std::filesystem::path& file, GeneraliseRun& g) {
  std::ifstream in(file);
  if (!in) return;
  try {
    const json j = json::parse(in);
    const auto num = [&j](const char* key) -> std::optional<double> {
      const auto it = j.find(key);
      if (it == j.end() || !it->is_number()) return std::nullopt;
      return it->get<double>();
    };
    g.initial_error_px = num("initial_error_px");
    g.true_error_px = num("true_final_error_px");
    if (const auto b = num("action_budget")) g.action_budget = static_cast<int>(*b);
    if (const auto s = num("stretch_clamps")) g.stretch_clamps = static_cast<std::uint64_t>(*s);
  } catch (const std::exception&) {
    // The record was measured from this file; a reader that fails now leaves
    // the extras unknown rather than the run unmeasured.
  }
}

// The tracker's most frequent reason for an invalid TTP in test.csv (its
// last two columns, ttp1_why and ttp2_why), with its count: "merged x402";
// "" without the file (the baselines write none) or an invalid TTP.
std::string top_invalid_reason(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) return "";
  std::map<std::string, int> n;
  while (std::getline(in, line)) {
    const std::size_t b = line.rfind(',');
    const std::size_t a = b == std::string::npos || b == 0 ? b : line.rfind(',', b - 1);
    if (a == std::string::npos) continue;
    for (const std::string& why : {line.substr(a + 1, b - a - 1), line.substr(b + 1)})
      if (why != "valid") ++n[why];
  }
  const auto top = std::max_element(
      n.begin(), n.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  return top == n.end() ? "" : top->first + " x" + std::to_string(top->second);
}

std::string px(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f px", v);
  return b;
}

void explain(GeneraliseRun& g) {
  if (g.outcome == RunOutcome::failed) {
    g.cause = "failed to run";
    g.what_went_wrong = g.failure;
    return;
  }
  if (g.outcome == RunOutcome::missing) {
    g.cause = "not run";
    g.what_went_wrong = "the sweep stopped before this run finished";
    return;
  }
  if (g.success) return;
  const std::uint64_t clamps = g.stretch_clamps.value_or(0);
  const bool out_of_budget = g.action_budget && g.actions >= *g.action_budget;
  if (g.occluded > 0) {
    g.cause = "occluded";
  } else if (clamps > 0) {
    g.cause = "stretch cap";
  } else {
    g.cause = out_of_budget ? "budget" : "stopped early";
  }
  std::string w = "final error " + px(g.final_error_px);
  if (g.true_error_px) w += " (true " + px(*g.true_error_px) + ")";
  if (g.initial_error_px) w += " from " + px(*g.initial_error_px);
  w += ", " + std::to_string(g.actions) + " actions";
  if (g.action_budget) w += " of " + std::to_string(*g.action_budget);
  w += ", " + std::to_string(g.occluded) + " occluded decisions";
  if (!g.invalid_why.empty()) w += " (tracker: " + g.invalid_why + ")";
  if (g.stretch_clamps) w += ", " + std::to_string(clamps) + " stretch clamps";
  g.what_went_wrong = w;
}

}  // namespace

SweepResult<std::vector<std::string>> scene_files(const std::vector<std::string>& entries) {
  std::vector<std::string> out;
  for (const std::string& e : entries) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(e, ec)) {
      out.push_back(e);
      continue;
    }
    if (!std::filesystem::is_directory(e, ec))
      return SweepError{"--scenes: " + e + ": neither a scene file nor a folder"};
    std::vector<std::string> in_dir;
    for (const auto& f : std::filesystem::directory_iterator(e, ec))
      if (f.is_regular_file() && f.path().extension() == ".yaml") in_dir.push_back(f.path());
    if (ec) return SweepError{"--scenes: " + e + ": " + ec.message()};
    if (in_dir.empty()) return SweepError{"--scenes: " + e + ": no *.yaml scene in the folder"};
    std::sort(in_dir.begin(), in_dir.end());
    out.insert(out.end(), in_dir.begin(), in_dir.end());
  }
  return out;
}

SweepResult<std::string> program_revision(const std::string& program) {
  const std::string cmd = "'" + program + "' --version 2>/dev/null";
  if (program.find('\'') != std::string::npos)
    return SweepError{"--program: " + program + ": a path with a quote"};
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return SweepError{"--program: " + program + ": cannot run"};
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  const int status = ::pclose(p);
  const std::size_t at = text.find(" git ");
  if (status != 0 || at == std::string::npos)
    return SweepError{"--program: " + program + ": --version names no git revision"};
  std::string rev = text.substr(at + 5);
  while (!rev.empty() && (rev.back() == '\n' || rev.back() == ' ')) rev.pop_back();
  if (rev.empty()) return SweepError{"--program: " + program + ": --version names no git revision"};
  return rev;
}

SweepResult<std::vector<GeneraliseRun>> collect_generalise(const std::vector<SweepRun>& runs,
                                                           const std::vector<RunRecord>& records) {
  std::map<std::string, double> obliquity;  // by scene file
  std::vector<GeneraliseRun> out;
  for (std::size_t i = 0; i < runs.size() && i < records.size(); ++i) {
    const SweepRun& r = runs[i];
    const RunRecord& rec = records[i];
    auto it = obliquity.find(r.scene_file);
    if (it == obliquity.end()) {
      try {
        const sim::Scene s = load_scene(r.scene_file);
        it = obliquity.emplace(r.scene_file, camera_obliquity_deg(s.camera)).first;
      } catch (const std::exception& e) {
        return SweepError{e.what()};
      }
    }
    GeneraliseRun g;
    g.scene = r.scene;
    g.scene_file = r.scene_file;
    g.method = r.method;
    g.seed = r.seed;
    g.outcome = rec.outcome;
    g.failure = rec.failure;
    g.obliquity_deg = it->second;
    if (rec.outcome == RunOutcome::measured) {
      g.success = rec.success;
      g.final_error_px = rec.final_error_px;
      g.actions = rec.actions;
      g.actions_to_success = rec.actions_to_success;
      g.occluded = rec.occluded;
      read_summary_extras(r.dir / "test" / "summary.json", g);
      if (!g.success && g.occluded > 0)
        g.invalid_why = top_invalid_reason(r.dir / "test" / "test.csv");
    }
    explain(g);
    out.push_back(std::move(g));
  }
  return out;
}

namespace {

MethodSummary summarise_one(RunMethod m, const std::vector<GeneraliseRun>& runs,
                            const GeneraliseBins& bins) {
  MethodSummary s;
  s.method = m;
  std::vector<double> fin, tru, ats, init, obl;
  std::vector<bool> ok;
  for (const GeneraliseRun& g : runs) {
    if (g.method != m) continue;
    ++s.runs;
    if (g.outcome == RunOutcome::failed) ++s.failed_to_run;
    if (g.outcome == RunOutcome::missing) ++s.missing;
    if (g.outcome != RunOutcome::measured) continue;
    ++s.measured;
    if (g.success) ++s.successes;
    fin.push_back(g.final_error_px);
    if (g.true_error_px) tru.push_back(*g.true_error_px);
    if (g.success && g.actions_to_success) ats.push_back(*g.actions_to_success);
    if (g.occluded > 0) ++s.runs_occluded;
    s.occluded_decisions += static_cast<std::uint64_t>(g.occluded);
    if (g.stretch_clamps.value_or(0) > 0) ++s.runs_stretch_capped;
    init.push_back(g.initial_error_px.value_or(std::nan("")));
    obl.push_back(g.obliquity_deg);
    ok.push_back(g.success);
  }
  s.ci = clopper_pearson(s.successes, s.measured);
  s.median_final_error_px = median(fin);
  s.median_true_error_px = median(tru);
  s.median_actions_to_success = median(ats);
  s.by_initial_error = bin_success(init, ok, bins.initial_error_px);
  s.by_obliquity = bin_success(obl, ok, bins.obliquity_deg);
  return s;
}

}  // namespace

std::vector<MethodSummary> summarise_generalise(const std::vector<GeneraliseRun>& runs,
                                                const GeneraliseBins& bins) {
  std::vector<MethodSummary> out;
  for (const RunMethod m : {RunMethod::qlearning, RunMethod::broyden, RunMethod::random}) {
    MethodSummary s = summarise_one(m, runs, bins);
    if (s.runs > 0) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace tissueq::system
