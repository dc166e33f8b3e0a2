// A sweep run's record (run.json) and its measurement from the children's
// summaries. nlohmann-json throws: every exception stops here.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "tissueq-sweep-run/1";

std::optional<json> read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::string record_json(const SweepRun& run, const RunRecord& rec) {
  json j = {{"format", kFormat},
            {"scene_file", run.scene_file},
            {"scene", run.scene},
            {"scene_hash", rec.scene_hash},
            {"git_revision", rec.git_revision},
            {"method", method_name(run.method)},
            {"seed", run.seed},
            {"outcome", outcome_name(rec.outcome)}};
  if (rec.outcome == RunOutcome::failed) j["failure"] = rec.failure;
  if (rec.outcome == RunOutcome::measured) {
    j["success"] = rec.success;
    j["final_error_px"] = rec.final_error_px;
    j["actions"] = rec.actions;
    j["actions_to_success"] = rec.actions_to_success ? json(*rec.actions_to_success) : json();
    j["occluded"] = rec.occluded;
    j["train_wall_s"] = rec.train_wall_s ? json(*rec.train_wall_s) : json();
  }
  return j.dump(2) + "\n";
}

std::optional<RunRecord> read_record(const std::filesystem::path& file) {
  const auto j = read_json(file);
  if (!j || !j->is_object()) return std::nullopt;
  try {
    if (j->value("format", "") != kFormat) return std::nullopt;
    RunRecord r;
    const std::string outcome = j->at("outcome").get<std::string>();
    if (outcome == "measured") {
      r.outcome = RunOutcome::measured;
    } else if (outcome == "failed") {
      r.outcome = RunOutcome::failed;
    } else {
      return std::nullopt;
    }
    r.scene_hash = j->at("scene_hash").get<std::string>();
    r.git_revision = j->at("git_revision").get<std::string>();
    r.failure = j->value("failure", "");
    if (r.outcome == RunOutcome::measured) {
      r.success = j->at("success").get<bool>();
      r.final_error_px = j->at("final_error_px").get<double>();
      r.actions = j->at("actions").get<int>();
      const json& ts = j->at("actions_to_success");
      if (!ts.is_null()) r.actions_to_success = ts.get<int>();
      r.occluded = j->at("occluded").get<int>();
      const json& w = j->at("train_wall_s");
      if (!w.is_null()) r.train_wall_s = w.get<double>();
    }
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string started_json(const SweepRun& run, const RunStart& start) {
  json j = {{"format", kFormat},
            {"scene_file", run.scene_file},
            {"scene", run.scene},
            {"scene_hash", run.scene_hash},
            {"method", method_name(run.method)},
            {"seed", run.seed},
            {"outcome", "started"},
            {"started_by", start.started_by},
            {"slurm_job", start.slurm_job},
            {"started_at_unix", start.started_at_unix}};
  return j.dump(2) + "\n";
}

std::optional<RunStart> read_started(const std::filesystem::path& file) {
  const auto j = read_json(file);
  if (!j || !j->is_object()) return std::nullopt;
  try {
    if (j->value("format", "") != kFormat || j->value("outcome", "") != "started")
      return std::nullopt;
    return RunStart{j->at("started_by").get<std::string>(), j->at("slurm_job").get<std::string>(),
                    j->at("started_at_unix").get<std::int64_t>()};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<SweepError> write_text_atomic(const std::filesystem::path& file,
                                            const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) return SweepError{tmp.string() + ": cannot write"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return SweepError{file.string() + ": " + ec.message()};
  return std::nullopt;
}

std::optional<SweepError> write_run_json(const SweepRun& run, const std::string& text) {
  return write_text_atomic(run.dir / "run.json", text);
}

bool record_matches(const SweepRun& run, const RunRecord& rec, const std::string& revision) {
  return rec.outcome == RunOutcome::measured && rec.scene_hash == run.scene_hash &&
         rec.git_revision == revision;
}

RunRecord measure_run(const SweepRun& run) {
  RunRecord r;
  r.scene_hash = run.scene_hash;
  r.outcome = RunOutcome::failed;
  const auto t = read_json(run.dir / "test" / "summary.json");
  if (!t || !t->is_object() || t->value("partial", true)) {
    r.failure = "test/summary.json: missing, malformed or partial";
    return r;
  }
  try {
    r.success = t->at("success").get<bool>();
    const json& fe = t->at("final_error_px");
    if (!fe.is_number()) throw std::runtime_error("final_error_px");
    r.final_error_px = fe.get<double>();
    r.actions = t->at("actions").get<int>();
    const auto ts = t->find("actions_to_success");
    if (ts != t->end() && !ts->is_null()) r.actions_to_success = ts->get<int>();
    r.occluded = t->value("occluded", 0);
  } catch (const std::exception& e) {
    r.failure = std::string("test/summary.json: ") + e.what();
    return r;
  }
  if (run.method == RunMethod::qlearning) {
    const auto tr = read_json(run.dir / "train" / "summary.json");
    if (!tr || !tr->is_object() || tr->value("partial", true)) {
      r.failure = "train/summary.json: missing, malformed or partial";
      return r;
    }
    const auto w = tr->find("wall_s");
    if (w != tr->end() && w->is_number()) r.train_wall_s = w->get<double>();
  }
  r.outcome = RunOutcome::measured;
  return r;
}

}  // namespace tissueq::system
