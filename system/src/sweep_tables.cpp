// The sweep's tables from its runs' records: only measured runs enter the
// rates and the medians; runs that failed to run and missing runs are counted
// apart and named (docs/reproduction.md "Sweep files").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "tissueq/system/csv.hpp"
#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// "-" (tables) or "" (CSV) for a value that is not there.
std::string fmt(double v, int prec, const char* none = "") {
  if (!std::isfinite(v)) return none;
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

struct Group {
  std::size_t runs = 0, measured = 0, successes = 0, failed = 0, missing = 0;
  std::vector<double> final_err, to_success, wall;
};

void add_run_row(CsvWriter& w, const SweepRun& r, const RunRecord& rec) {
  const bool m = rec.outcome == RunOutcome::measured;
  const std::string seed = std::to_string(r.seed);
  const std::string actions = m ? std::to_string(rec.actions) : "";
  const std::string ts = m && rec.actions_to_success ? std::to_string(*rec.actions_to_success) : "";
  const std::string wall = m && rec.train_wall_s ? fmt(*rec.train_wall_s, 2) : "";
  const std::string occluded = m ? std::to_string(rec.occluded) : "";
  w.row({r.scene, r.scene_file, method_name(r.method), seed, outcome_name(rec.outcome),
         rec.resumed ? "1" : "0", m ? (rec.success ? "1" : "0") : "",
         m ? fmt(rec.final_error_px, 2) : "", actions, ts, wall, occluded, rec.failure});
}

void add_group(Group& g, const RunRecord& rec) {
  ++g.runs;
  if (rec.outcome == RunOutcome::failed) ++g.failed;
  if (rec.outcome == RunOutcome::missing) ++g.missing;
  if (rec.outcome != RunOutcome::measured) return;
  ++g.measured;
  g.successes += rec.success ? 1 : 0;
  g.final_err.push_back(rec.final_error_px);
  if (rec.success && rec.actions_to_success) g.to_success.push_back(*rec.actions_to_success);
  if (rec.train_wall_s) g.wall.push_back(*rec.train_wall_s);
}

void add_group_rows(CsvWriter& csv, std::ostringstream& md, const std::string& scene,
                    const std::string& method, const Group& g) {
  const double rate = g.measured > 0 ? static_cast<double>(g.successes) / g.measured : NAN;
  const double wmax = g.wall.empty() ? NAN : *std::max_element(g.wall.begin(), g.wall.end());
  const double fe50 = quantile(g.final_err, 0.5), fe90 = quantile(g.final_err, 0.9);
  const double ts50 = quantile(g.to_success, 0.5), w50 = quantile(g.wall, 0.5);
  csv.row({scene, method, std::to_string(g.runs), std::to_string(g.measured),
           std::to_string(g.successes), fmt(rate, 3), fmt(fe50, 2), fmt(fe90, 2), fmt(ts50, 1),
           fmt(w50, 2), fmt(wmax, 2), std::to_string(g.failed), std::to_string(g.missing)});
  const std::string success = g.measured == 0
                                  ? "-"
                                  : std::to_string(g.successes) + "/" + std::to_string(g.measured) +
                                        " (" + fmt(100.0 * rate, 0) + " %)";
  md << "| " << scene << " | " << method << " | " << success << " | " << fmt(fe50, 1, "-") << " | "
     << fmt(fe90, 1, "-") << " | " << fmt(ts50, 0, "-") << " | "
     << (g.wall.empty() ? std::string("-") : fmt(w50, 1) + " / " + fmt(wmax, 1)) << " | "
     << g.failed << " | " << g.missing << " |\n";
}

}  // namespace

SweepTables tabulate_sweep(const std::vector<SweepRun>& runs,
                           const std::vector<RunRecord>& records) {
  SweepTables t;
  std::map<std::pair<std::string, std::string>, Group> groups;
  std::vector<std::pair<std::string, std::string>> order;
  CsvWriter runs_csv, csv;
  runs_csv.row({"scene", "scene_file", "method", "seed", "outcome", "resumed", "success",
                "final_error_px", "actions", "actions_to_success", "train_wall_s", "occluded",
                "failure"});
  std::ostringstream failed, missing;
  for (std::size_t i = 0; i < runs.size() && i < records.size(); ++i) {
    const SweepRun& r = runs[i];
    const RunRecord& rec = records[i];
    const auto key = std::make_pair(r.scene, std::string(method_name(r.method)));
    if (groups.find(key) == groups.end()) order.push_back(key);
    add_group(groups[key], rec);
    add_run_row(runs_csv, r, rec);
    ++t.counts.runs;
    t.counts.resumed += rec.resumed ? 1 : 0;
    if (rec.outcome == RunOutcome::measured) ++t.counts.measured;
    if (rec.outcome == RunOutcome::failed) {
      ++t.counts.failed;
      failed << "- " << r.label() << ": " << rec.failure << " (" << r.scene << "/"
             << method_name(r.method) << "/s" << r.seed << "/log.txt)\n";
    }
    if (rec.outcome == RunOutcome::missing) {
      missing << (t.counts.missing == 0 ? "" : ", ") << r.label();
      ++t.counts.missing;
    }
  }
  csv.row({"scene", "method", "runs", "measured", "successes", "success_rate",
           "final_error_median_px", "final_error_p90_px", "actions_to_success_median",
           "train_wall_median_s", "train_wall_max_s", "failed_to_run", "missing"});
  std::ostringstream md;
  md << "| scene | method | success | final error median (px) | final error p90 (px) | "
        "actions to success (median) | train wall median / max (s) | failed to run | missing |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& key : order) add_group_rows(csv, md, key.first, key.second, groups[key]);
  md << "\nSuccess counts measured runs only.\n";
  if (t.counts.failed > 0)
    md << "\n**" << t.counts.failed
       << " run(s) FAILED TO RUN** (errors of the sweep, not measured failures; not in the "
          "rates or medians):\n"
       << failed.str();
  if (t.counts.missing > 0)
    md << "\n**" << t.counts.missing
       << " run(s) MISSING** (the sweep stopped before they finished; not in the rates or "
          "medians): "
       << missing.str() << "\n";
  if (t.counts.resumed > 0)
    md << "\n"
       << t.counts.resumed << " of " << t.counts.runs
       << " runs reused from a previous sweep's records (same scene hash and git revision).\n";
  t.runs_csv = runs_csv.str();
  t.csv = csv.str();
  t.md = md.str();
  return t;
}

}  // namespace tissueq::system
