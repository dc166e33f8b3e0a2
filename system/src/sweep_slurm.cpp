// `tissueq sweep --slurm`: the job file, the batch script, the submission and
// Slurm's tools (sweep_slurm.hpp).
#include "tissueq/system/sweep_slurm.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace tissueq::system {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr const char* kJobFormat = "tissueq-sweep-slurm/1";

// A path Slurm's "#SBATCH" lines and a shell word take as is.
bool plain_path(const std::string& p) {
  if (p.empty()) return false;
  for (const char c : p)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string_view("/._-+,:=@").find(c) != std::string_view::npos))
      return false;
  return true;
}

}  // namespace

ToolResult run_tool(const std::vector<std::string>& argv) {
  int fds[2];
  if (argv.empty() || ::pipe(fds) != 0) return {};
  std::vector<std::string> words = argv;
  std::vector<char*> args;
  for (auto& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return {};
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ToolResult r;
  char buf[4096];
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) r.out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return {};
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (r.status == 127) r.status = -1;
  return r;
}

std::vector<std::vector<std::size_t>> pending_chunks(const std::vector<SweepRun>& runs,
                                                     const SlurmJobSpec& spec) {
  std::vector<std::vector<std::size_t>> chunks;
  const auto per = static_cast<std::size_t>(spec.runs_per_task > 0 ? spec.runs_per_task : 1);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto rec = read_record(runs[i].dir / "run.json");
    if (rec && record_matches(runs[i], *rec, spec.revision)) continue;
    if (chunks.empty() || chunks.back().size() == per) chunks.emplace_back();
    chunks.back().push_back(i);
  }
  return chunks;
}

std::string sbatch_script(const SlurmJob& job) {
  const SlurmJobSpec& s = job.spec;
  const std::string out = s.sweep.out.string();
  std::ostringstream o;
  o << "#!/bin/bash\n"
    << "# Written by `tissueq sweep --slurm` (" << kJobFormat << "): one array task per chunk\n"
    << "# of " << out << "/slurm/job.json; each run leaves <run>/run.json (docs/robustness.md).\n"
    << "#SBATCH --job-name=tissueq-sweep\n"
    << "#SBATCH --array=0-" << (job.chunks.empty() ? 0 : job.chunks.size() - 1);
  if (s.array_max > 0) o << "%" << s.array_max;
  o << "\n#SBATCH --time=" << s.time_limit_min << "\n"
    << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << out << "/slurm/task-%A_%a.log\n";
  if (!s.partition.empty()) o << "#SBATCH --partition=" << s.partition << "\n";
  for (const auto& e : s.sbatch_extra) o << "#SBATCH " << e << "\n";
  o << "exec '" << s.program << "' sweep task '" << out << "' --chunk \"$SLURM_ARRAY_TASK_ID\"\n";
  return o.str();
}

std::string job_json(const SlurmJob& job) {
  const SlurmJobSpec& s = job.spec;
  json j = {{"format", kJobFormat},
            {"scenes", s.sweep.scenes},
            {"seeds", s.seeds},
            {"baselines", s.sweep.baselines},
            {"out", s.sweep.out},
            {"program", s.program},
            {"revision", s.revision},
            {"array_max", s.array_max},
            {"partition", s.partition},
            {"time_limit_min", s.time_limit_min},
            {"runs_per_task", s.runs_per_task},
            {"squeue", s.squeue},
            {"chunks", job.chunks},
            {"job_ids", job.job_ids}};
  return j.dump(1) + "\n";
}

SweepResult<SlurmJob> read_job(const fs::path& out_dir) {
  const fs::path file = out_dir / "slurm" / "job.json";
  std::ifstream in(file);
  if (!in) return SweepError{file.string() + ": cannot read (not a --slurm sweep folder?)"};
  try {
    const json j = json::parse(in);
    if (j.at("format") != kJobFormat) return SweepError{file.string() + ": not " + kJobFormat};
    SlurmJob job;
    SlurmJobSpec& s = job.spec;
    s.sweep.scenes = j.at("scenes").get<std::vector<std::string>>();
    s.seeds = j.at("seeds").get<std::string>();
    auto seeds = parse_seeds(s.seeds);
    if (auto* e = std::get_if<SweepError>(&seeds))
      return SweepError{file.string() + ": " + e->message};
    s.sweep.seeds = std::get<std::vector<std::uint64_t>>(seeds);
    s.sweep.baselines = j.at("baselines").get<bool>();
    s.sweep.out = j.at("out").get<std::string>();
    s.program = j.at("program").get<std::string>();
    s.revision = j.at("revision").get<std::string>();
    s.array_max = j.at("array_max").get<int>();
    s.partition = j.at("partition").get<std::string>();
    s.time_limit_min = j.at("time_limit_min").get<int>();
    s.runs_per_task = j.at("runs_per_task").get<int>();
    s.squeue = j.at("squeue").get<std::string>();
    job.chunks = j.at("chunks").get<std::vector<std::vector<std::size_t>>>();
    job.job_ids = j.at("job_ids").get<std::vector<std::string>>();
    return job;
  } catch (const std::exception& e) {
    return SweepError{file.string() + ": malformed: " + e.what()};
  }
}

SweepResult<bool> slurm_job_active(const std::string& squeue, const std::string& job) {
  const ToolResult r = run_tool({squeue, "-h", "-j", job, "-o", "%T"});
  if (r.status < 0) return SweepError{squeue + ": cannot run (is Slurm installed?)"};
  if (r.status != 0) {
    if (r.out.find("Invalid job id") != std::string::npos) return false;  // long gone
    return SweepError{squeue + " -j " + job + ": " + r.out.substr(0, r.out.find('\n'))};
  }
  std::istringstream lines(r.out);
  std::string state;
  while (std::getline(lines, state))
    if (!state.empty()) return true;  // squeue lists only jobs not yet ended
  return false;
}

SweepResult<SlurmJob> submit_sweep(const SlurmJobSpec& spec_in) {
  SlurmJob job;
  job.spec = spec_in;
  SlurmJobSpec& s = job.spec;
  s.sweep.out = fs::absolute(s.sweep.out).lexically_normal();
  for (auto& f : s.sweep.scenes) f = fs::absolute(f).lexically_normal().string();
  if (!plain_path(s.sweep.out.string()))
    return SweepError{"--out: '" + s.sweep.out.string() +
                      "': for --slurm use letters, digits and /._-+,:=@ only (an #SBATCH path)"};
  if (s.program.find('\'') != std::string::npos)
    return SweepError{"the binary's path holds a quote"};
  if (auto old = read_job(s.sweep.out); std::holds_alternative<SlurmJob>(old)) {
    job.job_ids = std::get<SlurmJob>(old).job_ids;
    for (const auto& id : job.job_ids) {
      auto active = slurm_job_active(s.squeue, id);
      if (auto* e = std::get_if<SweepError>(&active)) return *e;
      if (std::get<bool>(active))
        return SweepError{s.sweep.out.string() + ": Slurm job " + id +
                          " of this folder is still queued or running (wait, or scancel " + id +
                          ")"};
    }
  }
  auto runs = plan_sweep(s.sweep);
  if (auto* e = std::get_if<SweepError>(&runs)) return *e;
  job.chunks = pending_chunks(std::get<std::vector<SweepRun>>(runs), s);
  std::error_code ec;
  fs::create_directories(s.sweep.out / "slurm", ec);
  if (ec) return SweepError{(s.sweep.out / "slurm").string() + ": " + ec.message()};
  if (auto e = write_text_atomic(s.sweep.out / "slurm" / "job.json", job_json(job))) return *e;
  if (job.chunks.empty()) return job;
  const fs::path script = s.sweep.out / "slurm" / "sweep.sbatch";
  if (auto e = write_text_atomic(script, sbatch_script(job))) return *e;
  const ToolResult r = run_tool({s.sbatch, "--parsable", script.string()});
  if (r.status != 0)
    return SweepError{s.sbatch + ": " +
                      (r.status < 0 ? "cannot run (is Slurm installed?)"
                                    : "exit " + std::to_string(r.status) + ": " +
                                          r.out.substr(0, r.out.find('\n')))};
  const std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    return SweepError{s.sbatch + ": unexpected answer '" + r.out.substr(0, 80) + "'"};
  job.job_ids.push_back(id);
  if (auto e = write_text_atomic(s.sweep.out / "slurm" / "job.json", job_json(job))) return *e;
  return job;
}

}  // namespace tissueq::system
