// The sweep's runs as child processes: each child in its own process group
// with PR_SET_PDEATHSIG, so that a sweep killed by any signal (SIGKILL too)
// takes its children with it; a stop is forwarded to every group, then
// SIGKILL after a grace period. One record per finished run.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>

#include "tissueq/system/sweep.hpp"

namespace tissueq::system {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

SweepResult<pid_t> spawn(const SweepRunOptions& o, const std::vector<std::string>& args,
                         const fs::path& log) {
  std::vector<std::string> words{o.argv0};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return SweepError{log.string() + ": " + std::strerror(errno)};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    return SweepError{std::string("sweep: fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the sweep died before prctl
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(o.program.c_str(), argv.data());
    const char* msg = "sweep: cannot run the child program\n";
    [[maybe_unused]] const auto n = ::write(2, msg, std::strlen(msg));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also in the parent: no window where a stop misses the group
  ::close(fd);
  return pid;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + ::strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// The log's last non-empty line (what the child said last), at most 200 chars.
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.size() > 200) last = last.substr(0, 200) + "...";
  return last.empty() ? "(nothing in log.txt)" : last;
}

std::optional<SweepError> write_record(const SweepRun& run, const RunRecord& rec) {
  return write_run_json(run, record_json(run, rec));
}

struct Running {
  std::size_t run = 0, step = 0;
};

class Runner {
 public:
  Runner(const std::vector<SweepRun>& runs, const SweepRunOptions& o)
      : runs_(runs), o_(o), records_(runs.size()) {}

  SweepResult<std::vector<RunRecord>> run() {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      auto old = read_record(runs_[i].dir / "run.json");
      if (old && record_matches(runs_[i], *old, o_.revision)) {
        records_[i] = *old;
        records_[i].resumed = true;
        finished(i);
        continue;
      }
      std::error_code ec;  // a stale or partial run's files go before it is redone
      fs::remove_all(runs_[i].dir, ec);
      if (ec) return SweepError{runs_[i].dir.string() + ": " + ec.message()};
      queue_.push_back(i);
    }
    while ((next_ < queue_.size() && stop_ == 0) || !running_.empty()) {
      if (auto e = step()) {
        abort_all();
        return *e;
      }
    }
    return records_;
  }

 private:
  std::optional<SweepError> start(std::size_t i, std::size_t step) {
    const SweepRun& r = runs_[i];
    std::error_code ec;
    fs::create_directories(r.dir, ec);
    if (ec) return SweepError{r.dir.string() + ": " + ec.message()};
    if (step == 0) {
      RunStart st = o_.start;
      st.started_at_unix = static_cast<std::int64_t>(::time(nullptr));
      if (auto e = write_run_json(r, started_json(r, st))) return e;
    }
    auto pid = spawn(o_, r.steps[step], r.dir / "log.txt");
    if (auto* e = std::get_if<SweepError>(&pid)) return *e;
    running_[std::get<pid_t>(pid)] = {i, step};
    return std::nullopt;
  }

  void poll_stop() {
    const auto now = Clock::now();
    if (stop_ == 0) {
      stop_ = o_.stop_requested();
      if (stop_ == 0) return;
      for (const auto& [pid, r] : running_) ::kill(-pid, stop_);
      deadline_ = now + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(o_.stop_grace_s));
    } else if (!killed_ && now > deadline_) {
      for (const auto& [pid, r] : running_) ::kill(-pid, SIGKILL);
      killed_ = true;
    }
  }

  std::optional<SweepError> step() {
    poll_stop();
    while (stop_ == 0 && running_.size() < static_cast<std::size_t>(o_.jobs) &&
           next_ < queue_.size())
      if (auto e = start(queue_[next_++], 0)) return e;
    if (running_.empty()) return std::nullopt;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR)
      return SweepError{std::string("sweep: waitpid: ") + std::strerror(errno)};
    if (pid <= 0) {
      ::usleep(20000);
      return std::nullopt;
    }
    const auto it = running_.find(pid);
    if (it == running_.end()) return std::nullopt;
    const Running done = it->second;
    running_.erase(it);
    if (stop_ != 0) return std::nullopt;  // stopped: the run stays missing
    const SweepRun& r = runs_[done.run];
    RunRecord& rec = records_[done.run];
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (ok && done.step + 1 < r.steps.size()) return start(done.run, done.step + 1);
    if (ok) {
      rec = measure_run(r);
    } else {
      rec.scene_hash = r.scene_hash;
      rec.outcome = RunOutcome::failed;
      rec.failure =
          r.steps[done.step][0] + ": " + describe(status) + ": " + last_line(r.dir / "log.txt");
    }
    rec.git_revision = o_.revision;
    if (auto e = write_record(r, rec)) return e;
    finished(done.run);
    return std::nullopt;
  }

  // The sweep cannot go on: no child outlives it.
  void abort_all() {
    for (const auto& [pid, r] : running_) ::kill(-pid, SIGKILL);
    for (const auto& [pid, r] : running_) ::waitpid(pid, nullptr, 0);
    running_.clear();
  }

  void finished(std::size_t i) {
    ++done_;
    if (o_.on_done) o_.on_done(done_, runs_.size(), runs_[i]);
  }

  const std::vector<SweepRun>& runs_;
  const SweepRunOptions& o_;
  std::vector<RunRecord> records_;
  std::vector<std::size_t> queue_;
  std::size_t next_ = 0, done_ = 0;
  std::map<pid_t, Running> running_;
  int stop_ = 0;
  bool killed_ = false;
  Clock::time_point deadline_{};
};

}  // namespace

SweepResult<std::vector<RunRecord>> run_sweep(const std::vector<SweepRun>& runs,
                                              const SweepRunOptions& o) {
  if (o.jobs < 1) return SweepError{"--jobs: must be >= 1"};
  Runner r(runs, o);
  return r.run();
}

}  // namespace tissueq::system
