#include "cyclictest.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tissueq::cli {

namespace {

std::string find_cyclictest() {
  for (const char* dir : {"/usr/bin", "/usr/local/bin", "/usr/sbin"}) {
    const std::string p = std::string(dir) + "/cyclictest";
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  throw std::runtime_error("cyclictest not found: install rt-tests (make deps does)");
}

}  // namespace

void CyclictestResult::merge(const CyclictestResult& o) {
  if (bins.size() < o.bins.size()) bins.resize(o.bins.size(), 0);
  for (std::size_t i = 0; i < o.bins.size(); ++i) bins[i] += o.bins[i];
  overflows += o.overflows;
  total += o.total;
  if (o.max_us > max_us) max_us = o.max_us;
  if (command.empty()) command = o.command;
}

double CyclictestResult::quantile_us(double q) const {
  if (total == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    seen += bins[i];
    if (seen >= rank && bins[i] > 0) return std::min(static_cast<double>(i) + 0.5, max_us);
  }
  return max_us;
}

std::uint64_t CyclictestResult::at_least_us(int us) const {
  std::uint64_t n = overflows;
  for (std::size_t i = us > 0 ? static_cast<std::size_t>(us) : 0; i < bins.size(); ++i)
    n += bins[i];
  return n;
}

CyclictestResult run_cyclictest(const CyclictestOptions& opt) {
  const std::string exe = find_cyclictest();
  const auto hist = std::filesystem::temp_directory_path() /
                    ("tissueq-cyclictest-" + std::to_string(getpid()) + ".hist");
  std::vector<std::string> args = {
      exe,
      "-q",
      "-t",
      "1",
      "-p",
      std::to_string(opt.priority),
      "-i",
      std::to_string(opt.interval_us),
      "-l",
      std::to_string(static_cast<long>(std::llround(opt.seconds * 1e6 / opt.interval_us))),
      "-h",
      std::to_string(opt.histogram_us),
      "--histfile=" + hist.string()};
  if (opt.mlock) args.emplace_back("-m");
  if (opt.cpu >= 0) args.push_back("-a" + std::to_string(opt.cpu));
  CyclictestResult res;
  for (const auto& a : args) res.command += (res.command.empty() ? "" : " ") + a;

  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cyclictest: fork failed");
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(hist);
    throw std::runtime_error("cyclictest failed (exit " + std::to_string(WEXITSTATUS(status)) +
                             "): " + res.command);
  }
  std::ifstream in(hist);
  if (!in) throw std::runtime_error("cyclictest wrote no histogram: " + hist.string());
  res.bins.assign(static_cast<std::size_t>(opt.histogram_us), 0);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      unsigned long long v = 0;
      if (std::sscanf(line.c_str(), "# Histogram Overflows: %llu", &v) == 1) res.overflows = v;
      if (std::sscanf(line.c_str(), "# Max Latencies: %llu", &v) == 1)
        res.max_us = static_cast<double>(v);
      continue;
    }
    unsigned long long bin = 0;
    unsigned long long count = 0;
    if (std::sscanf(line.c_str(), "%llu %llu", &bin, &count) == 2 && bin < res.bins.size()) {
      res.bins[bin] += count;
    }
  }
  std::filesystem::remove(hist);
  for (auto c : res.bins) res.total += c;
  res.total += res.overflows;
  return res;
}

}  // namespace tissueq::cli
