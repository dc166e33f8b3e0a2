// `tissueq sweep --scenes F... --seeds 1-20 --out DIR [--jobs N]`: train and
// test every (scene, seed), and run the baselines (random actions, Broyden
// servo) on the same scenes and seeds, each in a child process of this same
// binary (at most N at once). Writes DIR/sweep.csv and DIR/sweep.md: per scene
// and method, success rate, final error median / p90 and actions to success
// (median over the successful runs), plus training wall time. Runs' own files
// stay under DIR/<scene>/<method>/s<seed>/. Ctrl-C stops the children (they
// mark their own results partial) and the tables say "partial".
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "run_output.hpp"
#include "tissueq/apps/atomic_file.hpp"
#include "tissueq/apps/progress.hpp"

namespace tissueq::cli {

namespace {

struct SweepOptions {
  std::vector<std::string> scenes;
  std::string seeds = "1-20";
  std::string out;
  int jobs = 2;
  bool no_baselines = false;
};

std::vector<std::uint64_t> parse_seeds(const std::string& spec) {
  std::vector<std::uint64_t> out;
  std::stringstream ss(spec);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      const auto dash = part.find('-');
      std::size_t used = 0;
      if (dash == std::string::npos) {
        out.push_back(std::stoull(part, &used));
        if (used != part.size()) throw std::invalid_argument(part);
      } else {
        const std::uint64_t a = std::stoull(part.substr(0, dash));
        const std::uint64_t b = std::stoull(part.substr(dash + 1));
        if (b < a || b - a > 100000) throw std::invalid_argument(part);
        for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
      }
    } catch (const std::exception&) {
      throw UsageError("--seeds: '" + spec + "' is not a list like 1-20 or 1,4,7-9");
    }
  }
  if (out.empty()) throw UsageError("--seeds: no seed given");
  return out;
}

// One run: a sequence of child commands (train then test, or one baseline).
struct Job {
  std::string scene_name;
  std::string method;  // "qlearning", "random", "broyden"
  std::uint64_t seed = 0;
  std::filesystem::path dir;
  std::vector<std::vector<std::string>> steps;
  std::size_t next = 0;
  bool failed = false;
};

pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "a");
    if (f != nullptr) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return pid;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string fmt(double v, int prec = 1) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

// Every (scene, seed) run: train + test for the Q-learner, one baseline
// command each for random actions and Broyden's servo.
std::vector<Job> plan_jobs(const SweepOptions& o, const std::vector<std::uint64_t>& seeds,
                           const std::filesystem::path& out) {
  std::vector<Job> jobs;
  for (const auto& scene : o.scenes) {
    const std::string name = std::filesystem::path(scene).stem().string();
    for (std::uint64_t seed : seeds) {
      const std::string s = std::to_string(seed);
      Job q{name, "qlearning", seed, out / name / "qlearning" / ("s" + s), {}, 0, false};
      q.steps.push_back({"tissueq", "train", "--scene", scene, "--seed", s, "--out",
                         (q.dir / "train").string(), "--quiet"});
      q.steps.push_back({"tissueq", "test", "--scene", scene, "--policy",
                         (q.dir / "train" / "policy.json").string(), "--out",
                         (q.dir / "test").string(), "--quiet", "--no-video"});
      jobs.push_back(q);
      if (o.no_baselines) continue;
      for (const char* kind : {"random", "broyden"}) {
        Job b{name, kind, seed, out / name / kind / ("s" + s), {}, 0, false};
        b.steps.push_back({"tissueq", "baseline", "--scene", scene, "--kind", kind, "--seed", s,
                           "--out", (b.dir / "test").string()});
        jobs.push_back(b);
      }
    }
  }

  return jobs;
}

struct SweepProgress {
  std::size_t done = 0;
  bool partial = false;
};

// Runs the jobs' steps in at most o.jobs child processes; a signal stops them
// (each child marks its own results partial).
SweepProgress run_jobs(const SweepOptions& o, std::vector<Job>& jobs) {
  apps::ProgressBar bar("sweep", jobs.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next_job = 0, done = 0;
  bool partial = false;
  auto start_step = [&](std::size_t i) {
    Job& j = jobs[i];
    std::filesystem::create_directories(j.dir);
    running[spawn(j.steps[j.next], j.dir / "log.txt")] = i;
  };
  while (done < jobs.size()) {
    while (!partial && running.size() < static_cast<std::size_t>(o.jobs) && next_job < jobs.size())
      start_step(next_job++);
    if (running.empty()) break;
    int status = 0;
    // Polled: the interrupt handler restarts a blocking waitpid (SA_RESTART).
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0) throw std::runtime_error("sweep: waitpid failed");
    if (pid == 0) {
      if (interrupted() && !partial) {
        partial = true;  // a terminal's Ctrl-C reaches the children too; kill() covers kill -INT
        for (const auto& [p, k] : running) kill(p, SIGINT);
      }
      usleep(20000);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    Job& j = jobs[i];
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) j.failed = true;
    if (ok && !partial && ++j.next < j.steps.size()) {
      start_step(i);
      continue;
    }
    ++done;
    bar.update(done, j.scene_name + " " + j.method + " s" + std::to_string(j.seed));
    if (interrupted() && !partial) {
      partial = true;
      for (const auto& [p, k] : running) kill(p, SIGINT);
    }
  }
  bar.finish();
  partial = partial || interrupted() || done < jobs.size();
  return {done, partial};
}

struct SweepTables {
  std::string runs_csv, csv, md;
};

// Per (scene, method): success rate, final error median / p90, actions to
// success, training wall time; and one row per run.
SweepTables tabulate(const std::vector<Job>& jobs) {
  struct Acc {
    int runs = 0, successes = 0, missing = 0;
    std::vector<double> final_err, to_success, wall;
  };
  std::map<std::pair<std::string, std::string>, Acc> acc;
  std::vector<std::pair<std::string, std::string>> order;
  std::ostringstream runs_csv;
  runs_csv << "scene,method,seed,success,final_error_px,actions,actions_to_success,train_wall_s,"
              "occluded\n";
  for (const Job& j : jobs) {
    const auto key = std::make_pair(j.scene_name, j.method);
    if (acc.find(key) == acc.end()) order.push_back(key);
    Acc& a = acc[key];
    ++a.runs;
    const nlohmann::json t = read_json(j.dir / "test" / "summary.json");
    const nlohmann::json tr =
        j.method == "qlearning" ? read_json(j.dir / "train" / "summary.json") : nullptr;
    double wall = NAN;
    if (tr.is_object() && tr.contains("wall_s")) wall = tr["wall_s"].get<double>();
    if (std::isfinite(wall)) a.wall.push_back(wall);
    if (!t.is_object() || t.value("partial", true)) {
      ++a.missing;
      runs_csv << j.scene_name << ',' << j.method << ',' << j.seed << ",,,,," << fmt(wall, 2)
               << ",\n";
      continue;
    }
    const bool success = t.value("success", false);
    const double fe = t.value("final_error_px", NAN);
    a.successes += success ? 1 : 0;
    a.final_err.push_back(fe);
    const bool has_ts = t.contains("actions_to_success") && !t["actions_to_success"].is_null();
    if (success && has_ts) a.to_success.push_back(t["actions_to_success"].get<double>());
    runs_csv << j.scene_name << ',' << j.method << ',' << j.seed << ',' << (success ? 1 : 0) << ','
             << fmt(fe, 2) << ',' << t.value("actions", 0) << ','
             << (has_ts ? std::to_string(t["actions_to_success"].get<int>()) : "") << ','
             << fmt(wall, 2) << ',' << t.value("occluded", 0) << '\n';
  }
  std::ostringstream csv, md;
  csv << "scene,method,runs,successes,success_rate,final_error_median_px,final_error_p90_px,"
         "actions_to_success_median,train_wall_median_s,train_wall_max_s,missing\n";
  md << "| scene | method | success | final error median (px) | final error p90 (px) | "
        "actions to success (median) | train wall median / max (s) |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& key : order) {
    const Acc& a = acc[key];
    const double rate = a.runs > 0 ? static_cast<double>(a.successes) / a.runs : 0.0;
    const double wmax = a.wall.empty() ? NAN : *std::max_element(a.wall.begin(), a.wall.end());
    csv << key.first << ',' << key.second << ',' << a.runs << ',' << a.successes << ','
        << fmt(rate, 3) << ',' << fmt(quantile(a.final_err, 0.5), 2) << ','
        << fmt(quantile(a.final_err, 0.9), 2) << ',' << fmt(quantile(a.to_success, 0.5), 1) << ','
        << fmt(quantile(a.wall, 0.5), 2) << ',' << fmt(wmax, 2) << ',' << a.missing << '\n';
    md << "| " << key.first << " | " << key.second << " | " << a.successes << "/" << a.runs << " ("
       << fmt(100.0 * rate, 0) << " %) | " << fmt(quantile(a.final_err, 0.5)) << " | "
       << fmt(quantile(a.final_err, 0.9)) << " | " << fmt(quantile(a.to_success, 0.5), 0) << " | "
       << (a.wall.empty() ? std::string("-") : fmt(quantile(a.wall, 0.5)) + " / " + fmt(wmax))
       << " |\n";
  }
  return {runs_csv.str(), csv.str(), md.str()};
}

int run_sweep(const SweepOptions& o) {
  if (o.jobs < 1) throw UsageError("--jobs: must be >= 1");
  const auto seeds = parse_seeds(o.seeds);
  apps::ensure_dir(o.out);
  const std::filesystem::path out(o.out);
  install_interrupt_handler();
  std::vector<Job> jobs = plan_jobs(o, seeds, out);
  const SweepProgress ran = run_jobs(o, jobs);
  const std::size_t done = ran.done;
  const bool partial = ran.partial;
  SweepTables t = tabulate(jobs);
  t.md += "\nseeds " + o.seeds + ", git " + git_revision() + (partial ? ", PARTIAL" : "") + "\n";
  apps::write_file_atomic(out / "runs.csv", t.runs_csv);
  apps::write_file_atomic(out / "sweep.csv", t.csv);
  apps::write_file_atomic(out / "sweep.md", t.md);
  nlohmann::json meta = {{"scenes", o.scenes},
                         {"seeds", o.seeds},
                         {"jobs", o.jobs},
                         {"partial", partial},
                         {"runs", jobs.size()},
                         {"finished", done},
                         {"git_revision", git_revision()}};
  apps::write_file_atomic(out / "sweep.json", meta.dump(2) + "\n");
  std::fputs(t.md.c_str(), stdout);
  return partial ? 130 : 0;
}

}  // namespace

void register_sweep(CLI::App& root, Registry& reg) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = root.add_subcommand(
      "sweep", "Train and test every (scene, seed) and the baselines; write a table");
  sub->add_option("--scenes", o->scenes, "scene files (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--seeds", o->seeds, "seeds, e.g. 1-20 or 1,3,5-7")->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--jobs", o->jobs, "child processes at once")->capture_default_str();
  sub->add_flag("--no-baselines", o->no_baselines, "only the Q-learner");
  reg.add(sub, [o] { return run_sweep(*o); });
}

}  // namespace tissueq::cli
