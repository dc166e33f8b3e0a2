// The generalisation benchmark's files: generalise.json, generalise.md (the
// method table with intervals, success per bin), failures.csv, failures.md.
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tissueq/system/csv.hpp"
#include "tissueq/system/generalise.hpp"

namespace tissueq::system {

namespace {

using nlohmann::json;

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
std::string fmt(const std::optional<double>& v, int prec, const char* none = "-") {
  return v ? fmt(*v, prec) : none;
}
json opt(const std::optional<double>& v) {
  return v ? json(*v) : json();
}

std::string rate(std::size_t k, std::size_t n, const Interval& ci) {
  if (n == 0) return "- | -";
  return std::to_string(k) + "/" + std::to_string(n) + " (" +
         fmt(100.0 * static_cast<double>(k) / static_cast<double>(n), 1) + " %) | [" +
         fmt(100.0 * ci.lo, 1) + ", " + fmt(100.0 * ci.hi, 1) + "] %";
}

json bins_json(const std::vector<SuccessBin>& bins) {
  json a = json::array();
  for (const SuccessBin& b : bins)
    a.push_back({{"lo", b.lo},
                 {"hi", b.hi},
                 {"runs", b.n},
                 {"successes", b.successes},
                 {"ci95", {b.ci.lo, b.ci.hi}}});
  return a;
}

json summary_json(const MethodSummary& s) {
  return {{"method", method_name(s.method)},
          {"runs", s.runs},
          {"measured", s.measured},
          {"failed_to_run", s.failed_to_run},
          {"missing", s.missing},
          {"successes", s.successes},
          {"success_rate",
           s.measured > 0 ? json(static_cast<double>(s.successes) / static_cast<double>(s.measured))
                          : json()},
          {"ci95", {s.ci.lo, s.ci.hi}},
          {"median_final_error_px", opt(s.median_final_error_px)},
          {"median_true_error_px", opt(s.median_true_error_px)},
          {"median_actions_to_success", opt(s.median_actions_to_success)},
          {"runs_occluded", s.runs_occluded},
          {"occluded_decisions", s.occluded_decisions},
          {"runs_stretch_capped", s.runs_stretch_capped},
          {"by_initial_error_px", bins_json(s.by_initial_error)},
          {"by_obliquity_deg", bins_json(s.by_obliquity)}};
}

void bin_table(std::ostringstream& md, const std::vector<MethodSummary>& sums, bool initial,
               const char* what) {
  if (sums.empty()) return;
  md << "\n| " << what << " |";
  for (const MethodSummary& s : sums) md << " " << method_name(s.method) << " | 95 % CI |";
  md << "\n|---|";
  for (std::size_t i = 0; i < sums.size(); ++i) md << "---|---|";
  md << "\n";
  const auto& first = initial ? sums[0].by_initial_error : sums[0].by_obliquity;
  for (std::size_t i = 0; i < first.size(); ++i) {
    md << "| " << fmt(first[i].lo, 0) << "-" << fmt(first[i].hi, 0) << " |";
    for (const MethodSummary& s : sums) {
      const SuccessBin& b = (initial ? s.by_initial_error : s.by_obliquity)[i];
      md << " " << rate(b.successes, b.n, b.ci) << " |";
    }
    md << "\n";
  }
}

std::string method_table(const std::vector<MethodSummary>& sums) {
  std::ostringstream md;
  md << "| method | runs | success | 95 % CI (Clopper-Pearson) | median final error px | "
        "median true error px | median actions to success | runs occluded (decisions) | "
        "runs at the stretch cap | failed to run | missing |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodSummary& s : sums) {
    md << "| " << method_name(s.method) << " | " << s.runs << " | "
       << rate(s.successes, s.measured, s.ci) << " | " << fmt(s.median_final_error_px, 1) << " | "
       << fmt(s.median_true_error_px, 1) << " | " << fmt(s.median_actions_to_success, 0) << " | "
       << s.runs_occluded << " (" << s.occluded_decisions << ") | " << s.runs_stretch_capped
       << " | " << s.failed_to_run << " | " << s.missing << " |\n";
  }
  return md.str();
}

void failures_files(const std::vector<GeneraliseRun>& runs, GeneraliseTables& t) {
  CsvWriter csv;
  csv.row({"scene", "scene_file", "method", "seed", "outcome", "cause", "initial_error_px",
           "final_error_px", "true_error_px", "actions", "action_budget", "occluded",
           "stretch_clamps", "obliquity_deg", "what_went_wrong"});
  std::map<std::string, std::map<std::string, std::size_t>> causes;  // method -> cause -> runs
  std::ostringstream list;
  list << "| scene | method | seed | cause | obliquity deg | what went wrong |\n"
          "|---|---|---|---|---|---|\n";
  for (const GeneraliseRun& g : runs) {
    if (g.cause.empty()) continue;
    const bool m = g.outcome == RunOutcome::measured;
    ++causes[method_name(g.method)][g.cause];
    csv.row({g.scene, g.scene_file, method_name(g.method), std::to_string(g.seed),
             outcome_name(g.outcome), g.cause, fmt(g.initial_error_px, 2, ""),
             m ? fmt(g.final_error_px, 2) : "", fmt(g.true_error_px, 2, ""),
             m ? std::to_string(g.actions) : "",
             g.action_budget ? std::to_string(*g.action_budget) : "",
             m ? std::to_string(g.occluded) : "",
             g.stretch_clamps ? std::to_string(*g.stretch_clamps) : "", fmt(g.obliquity_deg, 1),
             g.what_went_wrong});
    list << "| " << g.scene << " | " << method_name(g.method) << " | " << g.seed << " | " << g.cause
         << " | " << fmt(g.obliquity_deg, 1) << " | " << g.what_went_wrong << " |\n";
  }
  std::ostringstream md;
  md << "# Runs that did not succeed\n\n| method | cause | runs |\n|---|---|---|\n";
  for (const auto& [method, by] : causes)
    for (const auto& [cause, n] : by)
      md << "| " << method << " | " << cause << " | " << n << " |\n";
  md << "\n" << list.str();
  t.failures_csv = csv.str();
  t.failures_md = md.str();
}

}  // namespace

GeneraliseTables generalise_tables(const std::vector<GeneraliseRun>& runs,
                                   const std::vector<MethodSummary>& summaries,
                                   const std::string& title) {
  GeneraliseTables t;
  std::ostringstream md;
  md << "# " << title << "\n\n" << method_table(summaries);
  md << "\nSuccess by initial image error (px; tracked, at the start of the test episode):\n";
  bin_table(md, summaries, true, "initial error px");
  md << "\nSuccess by camera obliquity (deg between the optical axis and the tissue normal):\n";
  bin_table(md, summaries, false, "obliquity deg");
  t.md = md.str();
  json j = {{"format", "tissueq-generalise/1"}, {"title", title}, {"methods", json::array()}};
  std::size_t failures = 0;
  for (const GeneraliseRun& g : runs) failures += g.cause.empty() ? 0 : 1;
  for (const MethodSummary& s : summaries) j["methods"].push_back(summary_json(s));
  j["runs"] = runs.size();
  j["not_succeeded"] = failures;
  t.json = j.dump(2) + "\n";
  failures_files(runs, t);
  return t;
}

}  // namespace tissueq::system
