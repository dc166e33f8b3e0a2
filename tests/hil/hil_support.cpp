#include "hil_support.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <set>
#include <sstream>

extern char** environ;

namespace tissueq::hil {

Proc::Proc(const std::vector<std::string>& argv, const std::string& out_file,
           const std::string& err_file) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!out_file.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  if (!err_file.empty()) {
    posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  if (posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_GT(pid_, 0) << "could not start " << argv[0];
}

Proc::~Proc() {
  stop();
}

int Proc::wait() {
  if (pid_ <= 0) return status_;
  int st = 0;
  waitpid(pid_, &st, 0);
  pid_ = -1;
  status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return status_;
}

bool Proc::poll(int& status) {
  if (pid_ <= 0) {
    status = status_;
    return true;
  }
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) != pid_) return false;
  pid_ = -1;
  status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  status = status_;
  return true;
}

void Proc::stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  wait();
}

void Proc::signal(int sig) {
  if (pid_ > 0) kill(pid_, sig);
}

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool wait_for_text(const std::string& file, const std::string& text, int timeout_ms) {
  for (int t = 0; t <= timeout_ms; t += 50) {
    if (read_text(file).find(text) != std::string::npos) return true;
    usleep(50000);
  }
  return false;
}

int run(const std::vector<std::string>& argv) {
  Proc p(argv);
  return p.wait();
}

Master::Master() {
  EXPECT_TRUE(bus_.open(kIface)) << bus_.error();
}

bool Master::send(const fi::CanFrame& f) {
  const bool ok = bus_.send(f);
  EXPECT_TRUE(ok) << bus_.error();
  return ok;
}

bool Master::until(const std::function<bool(const Rx&)>& done, int timeout_ms) {
  const std::uint64_t end = fi::realtime_us() + 1000ull * static_cast<std::uint64_t>(timeout_ms);
  while (true) {
    const std::uint64_t now = fi::realtime_us();
    if (now >= end) return false;
    Rx rx{};
    const int r = bus_.receive(rx.frame, rx.stamp_us, static_cast<int>(end - now));
    if (r < 0) return false;
    if (r == 0) continue;
    log_.push_back(rx);
    if (done(rx)) return true;
  }
}

void Master::drain(int ms) {
  until([](const Rx&) { return false; }, ms);
}

namespace {
fi::SdoClient::State finish(Master& m, fi::SdoClient& c) {
  m.until([&](const Rx& rx) { return c.on_frame(rx.frame) != fi::SdoClient::State::kBusy; }, 2000);
  return c.state();
}
}  // namespace

fi::SdoClient::State Master::sdo_read(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                      std::uint32_t& value, std::uint32_t& abort) {
  fi::SdoClient c(2000000);
  fi::CanFrame tx;
  if (c.read(node, index, sub, fi::realtime_us(), tx) != fi::Result::kOk || !send(tx)) {
    return c.state();
  }
  const auto s = finish(*this, c);
  value = c.value();
  abort = c.abort_code();
  return s;
}

fi::SdoClient::State Master::sdo_write(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                       std::uint32_t value, std::uint8_t size,
                                       std::uint32_t& abort) {
  fi::SdoClient c(2000000);
  fi::CanFrame tx;
  if (c.write(node, index, sub, value, size, fi::realtime_us(), tx) != fi::Result::kOk ||
      !send(tx)) {
    return c.state();
  }
  const auto s = finish(*this, c);
  abort = c.abort_code();
  return s;
}

bool Master::setup(const std::vector<std::uint8_t>& nodes, const fi::CspSetup& cfg) {
  std::vector<std::array<fi::SdoStep, fi::kCspSetupSteps>> plans(nodes.size());
  std::vector<fi::SdoSequencer> seq(nodes.size(), fi::SdoSequencer(2000000));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    fi::build_csp_setup(nodes[i], cfg, plans[i].data(), plans[i].size());
    seq[i].start(nodes[i], plans[i].data(), plans[i].size());
  }
  auto pump = [&](const fi::CanFrame* rx) {
    bool running = false;
    for (auto& s : seq) {
      fi::CanFrame tx;
      bool out = false;
      s.step(rx, fi::realtime_us(), tx, out);
      if (out) send(tx);
      running |= s.state() == fi::SdoSequencer::State::kRunning;
    }
    return running;
  };
  if (!pump(nullptr)) return false;
  until([&](const Rx& rx) { return !pump(&rx.frame); }, 20000);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    if (seq[i].state() != fi::SdoSequencer::State::kDone) {
      ADD_FAILURE() << "node " << int(nodes[i]) << " setup step " << seq[i].failed_step()
                    << " abort 0x" << std::hex << seq[i].abort_code();
      return false;
    }
  }
  return true;
}

void Master::nmt(fi::NmtCommand c, std::uint8_t node) {
  fi::CanFrame f;
  ASSERT_EQ(fi::encode_nmt({c, node}, f), fi::Result::kOk);
  send(f);
}

std::vector<std::string> emulator(const std::string& nodes, const std::vector<std::string>& extra) {
  std::vector<std::string> a = {TISSUEQ_DRIVE_EMU, "--iface", kIface, "--nodes", nodes};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

bool wait_boot(Master& m, const std::vector<std::uint8_t>& nodes, int timeout_ms) {
  std::set<std::uint8_t> left(nodes.begin(), nodes.end());
  return m.until(
      [&](const Rx& rx) {
        fi::Heartbeat h;
        if (fi::decode_heartbeat(rx.frame, h) == fi::Result::kOk &&
            h.state == fi::NmtState::kBootUp) {
          left.erase(h.node);
        }
        return left.empty();
      },
      timeout_ms);
}

}  // namespace tissueq::hil
