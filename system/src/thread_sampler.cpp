// ThreadSampler (thread_sampler.hpp): /proc/self/task/*/stat and /proc/loadavg.
#include "tissueq/system/thread_sampler.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "tissueq/rt/clock.hpp"

namespace tissueq::system {

namespace {

// Reads a small /proc file into buf (NUL-terminated); its length, or -1.
int read_small(const char* path, char* buf, int size) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  const ssize_t n = ::read(fd, buf, static_cast<std::size_t>(size - 1));
  ::close(fd);
  if (n < 0) return -1;
  buf[n] = '\0';
  return static_cast<int>(n);
}

// /proc/loadavg: "0.50 0.40 0.30 R/T last_pid": R, the tasks runnable now.
int machine_runnable() {
  char buf[128];
  if (read_small("/proc/loadavg", buf, sizeof buf) < 0) return -1;
  double a = 0, b = 0, c = 0;
  int running = 0;
  if (std::sscanf(buf, "%lf %lf %lf %d/", &a, &b, &c, &running) != 4) return -1;
  return running;
}

// A task's stat line: state (field 3), comm (field 2, between the first '('
// and the last ')') and processor (field 39). false: unparsable.
bool parse_stat(char* buf, char& state, std::string& comm, int& cpu) {
  char* open = std::strchr(buf, '(');
  char* close = std::strrchr(buf, ')');
  if (open == nullptr || close == nullptr || close < open || close[1] == '\0') return false;
  comm.assign(open + 1, close);
  char* p = close + 2;
  state = *p;
  int field = 3;
  while (*p != '\0' && field < 39) {
    if (*p++ == ' ') ++field;
  }
  if (field != 39) return false;
  cpu = std::atoi(p);
  return true;
}

}  // namespace

ThreadSampler::ThreadSampler(std::int64_t interval_ns, std::size_t capacity)
    : interval_ns_(interval_ns), ring_(std::max<std::size_t>(capacity, 1)) {}

ThreadSampler::~ThreadSampler() {
  stop();
}

void ThreadSampler::start() {
  if (thread_.joinable()) return;
  if (machine_runnable() < 0) throw std::runtime_error("/proc/loadavg: cannot be read");
  taken_ = 0;
  busy_ns_ = 0;
  stop_.store(false, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

void ThreadSampler::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

int ThreadSampler::slot_of(int tid, const char* name) {
  for (std::size_t i = 0; i < tids_.size(); ++i) {
    if (tids_[i] == tid) return static_cast<int>(i);
  }
  tids_.push_back(tid);
  names_.push_back(std::string(name) + "/" + std::to_string(tid));
  return static_cast<int>(tids_.size() - 1);
}

void ThreadSampler::take(ThreadSample& s) {
  s = ThreadSample{};
  s.machine_runnable = machine_runnable();
  DIR* dir = ::opendir("/proc/self/task");
  if (dir == nullptr) return;
  char path[64];
  char buf[1024];
  std::string comm;
  while (const dirent* e = ::readdir(dir)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const int tid = std::atoi(e->d_name);
    if (tid == self_tid_) continue;
    std::snprintf(path, sizeof path, "/proc/self/task/%d/stat", tid);
    if (read_small(path, buf, sizeof buf) <= 0) continue;
    char state = '?';
    int cpu = -1;
    if (!parse_stat(buf, state, comm, cpu) || state != 'R') continue;
    if (s.runnable < ThreadSample::kMaxRunnable) {
      const auto k = static_cast<std::size_t>(s.runnable);
      s.slot[k] = static_cast<std::int16_t>(slot_of(tid, comm.c_str()));
      s.cpu[k] = static_cast<std::int16_t>(cpu);
    }
    ++s.runnable;
  }
  ::closedir(dir);
}

void ThreadSampler::run() {
  pthread_setname_np(pthread_self(), "tq-sample");
  self_tid_ = static_cast<int>(::syscall(SYS_gettid));
  std::int64_t next = rt::MonotonicClock::read_ns();
  while (!stop_.load(std::memory_order_acquire)) {
    next += interval_ns_;
    (void)rt::MonotonicClock::wait_until(next);
    const std::int64_t t0 = rt::MonotonicClock::read_ns();
    ThreadSample& s = ring_[taken_ % ring_.size()];
    take(s);
    s.t_ns = t0;
    busy_ns_ += rt::MonotonicClock::read_ns() - t0;
    ++taken_;
  }
}

double ThreadSampler::mean_sample_ns() const noexcept {
  return taken_ ? static_cast<double>(busy_ns_) / static_cast<double>(taken_) : 0.0;
}

std::vector<ThreadSample> ThreadSampler::samples() const {
  std::vector<ThreadSample> out;
  const std::size_t n = std::min<std::uint64_t>(taken_, ring_.size());
  const std::size_t first = taken_ > ring_.size() ? taken_ % ring_.size() : 0;
  for (std::size_t i = 0; i < n; ++i) out.push_back(ring_[(first + i) % ring_.size()]);
  return out;
}

std::vector<SlowCycle> ThreadSampler::attribute(const rt::CycleTrace& trace,
                                                std::int64_t period_ns) const {
  std::array<rt::CycleTraceRecord, rt::CycleTrace::kMaxKept> kept{};
  const int n = trace.sorted(kept);
  const std::vector<ThreadSample> all = samples();
  std::vector<SlowCycle> out;
  for (int i = 0; i < n; ++i) {
    SlowCycle sc;
    sc.cycle = kept[static_cast<std::size_t>(i)];
    for (const ThreadSample& s : all) {
      if (s.t_ns < sc.cycle.start_ns - period_ns || s.t_ns > sc.cycle.task_ns) continue;
      ++sc.samples;
      sc.max_machine_runnable = std::max(sc.max_machine_runnable, s.machine_runnable);
      const int shown = std::min(s.runnable, ThreadSample::kMaxRunnable);
      for (int k = 0; k < shown; ++k) {
        const auto j = static_cast<std::size_t>(k);
        const std::string what =
            names_[static_cast<std::size_t>(s.slot[j])] + "@" + std::to_string(s.cpu[j]);
        if (std::find(sc.runnable.begin(), sc.runnable.end(), what) == sc.runnable.end())
          sc.runnable.push_back(what);
      }
    }
    out.push_back(std::move(sc));
  }
  return out;
}

}  // namespace tissueq::system
