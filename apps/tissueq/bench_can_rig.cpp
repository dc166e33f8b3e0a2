#include "bench_can_rig.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <stdexcept>

extern char** environ;

namespace tissueq::cli {

std::string sibling(const char* name) {
  char buf[PATH_MAX] = {};
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  std::string self = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  const auto slash = self.rfind('/');
  return (slash == std::string::npos ? std::string(".") : self.substr(0, slash)) + "/" + name;
}

Child::Child(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  if (posix_spawn(&pid, a[0], nullptr, nullptr, a.data(), environ) != 0)
    throw std::runtime_error("bench can: cannot start " + argv[0]);
}

Child::~Child() {
  if (pid > 0) {
    ::kill(pid, SIGTERM);
    int st = 0;
    ::waitpid(pid, &st, 0);
  }
}

std::vector<std::string> emulator_argv(const std::string& emulator, const std::string& iface) {
  return {emulator.empty() ? sibling("tissueq-drive-emu") : emulator, "--iface", iface, "--nodes",
          "1-4"};
}

hal_can::CanArmConfig bench_arm_config(int period_us, int max_missed, int heartbeat_timeout_ms) {
  hal_can::CanArmConfig cfg;
  cfg.period_us = static_cast<std::uint32_t>(period_us);
  cfg.heartbeat_timeout_us = static_cast<std::uint32_t>(heartbeat_timeout_ms) * 1000u;
  cfg.max_missed_tpdo = static_cast<std::uint8_t>(max_missed);
  cfg.boot_timeout_us = 20000000;
  cfg.sdo_timeout_us = 500000;
  return cfg;
}

}  // namespace tissueq::cli
