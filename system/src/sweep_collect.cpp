// A Slurm sweep's array task (run_chunk) and its collection (collect_sweep):
// the local sweep's runner and records on the job file's plan
// (sweep_slurm.hpp).
#include <cstdio>
#include <ctime>
#include <map>

#include "tissueq/system/sweep_slurm.hpp"

namespace tissueq::system {

namespace {

namespace fs = std::filesystem;

struct Planned {
  SlurmJob job;
  std::vector<SweepRun> runs;
};

SweepResult<Planned> plan_of(const fs::path& out_dir) {
  auto job = read_job(out_dir);
  if (auto* e = std::get_if<SweepError>(&job)) return *e;
  Planned p{std::get<SlurmJob>(std::move(job)), {}};
  auto runs = plan_sweep(p.job.spec.sweep);
  if (auto* e = std::get_if<SweepError>(&runs)) return *e;
  p.runs = std::get<std::vector<SweepRun>>(std::move(runs));
  for (const auto& c : p.job.chunks)
    for (const std::size_t i : c)
      if (i >= p.runs.size())
        return SweepError{(out_dir / "slurm" / "job.json").string() + ": a chunk names run " +
                          std::to_string(i) + " of " + std::to_string(p.runs.size()) +
                          " (scenes or seeds changed?)"};
  return p;
}

std::string utc(std::int64_t t) {
  const std::time_t tt = static_cast<std::time_t>(t);
  std::tm tm{};
  ::gmtime_r(&tt, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// "sacct: TIMEOUT" when Slurm's accounting knows how the job ended, else "".
std::string sacct_state(const std::string& job) {
  const ToolResult r = run_tool({"sacct", "-n", "-X", "-P", "-j", job, "-o", "State"});
  if (r.status != 0) return "";
  const std::string s = r.out.substr(0, r.out.find('\n'));
  return s.empty() ? "" : "; sacct: " + s;
}

}  // namespace

SweepResult<std::vector<RunRecord>> run_chunk(const fs::path& out_dir, std::size_t chunk,
                                              SweepRunOptions options) {
  auto planned = plan_of(out_dir);
  if (auto* e = std::get_if<SweepError>(&planned)) return *e;
  const Planned& p = std::get<Planned>(planned);
  if (chunk >= p.job.chunks.size())
    return SweepError{"--chunk: " + std::to_string(chunk) + " is not one of the job's " +
                      std::to_string(p.job.chunks.size()) + " chunks"};
  std::vector<SweepRun> mine;
  for (const std::size_t i : p.job.chunks[chunk]) mine.push_back(p.runs[i]);
  options.jobs = 1;
  return run_sweep(mine, options);
}

SweepResult<Collected> collect_sweep(const fs::path& out_dir) {
  auto planned = plan_of(out_dir);
  if (auto* e = std::get_if<SweepError>(&planned)) return *e;
  Planned& p = std::get<Planned>(planned);
  Collected c;
  c.runs = std::move(p.runs);
  c.records.resize(c.runs.size());
  std::map<std::string, bool> active;  // per Slurm job, asked once
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    const SweepRun& r = c.runs[i];
    const fs::path file = r.dir / "run.json";
    if (auto rec = read_record(file)) {
      c.records[i] = *rec;
      continue;
    }
    const auto st = read_started(file);
    if (!st) continue;  // never started: missing
    if (!st->slurm_job.empty()) {
      auto it = active.find(st->slurm_job);
      if (it == active.end()) {
        auto a = slurm_job_active(p.job.spec.squeue, st->slurm_job);
        if (auto* e = std::get_if<SweepError>(&a)) return *e;
        it = active.emplace(st->slurm_job, std::get<bool>(a)).first;
      }
      if (it->second) {
        ++c.running;
        continue;
      }
    }
    RunRecord& rec = c.records[i];
    rec.outcome = RunOutcome::failed;
    rec.scene_hash = r.scene_hash;
    rec.git_revision = p.job.spec.revision;
    rec.failure = "started by " + st->started_by + " at " + utc(st->started_at_unix) +
                  ", no end record: killed (time limit, scancel or node failure)" +
                  (st->slurm_job.empty() ? "" : sacct_state(st->slurm_job));
    if (auto e = write_run_json(r, record_json(r, rec))) return *e;
    ++c.killed;
  }
  return c;
}

}  // namespace tissueq::system
