// `tissueq can scan` on the command line where no bus is needed: a missing
// interface is one line and exit 1; bad options exit 2. (A scan of a real bus
// runs in the qemu VM only; the scanner itself is tests/unit/hal_can.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome run(const std::string& args) {
  const std::string err =
      (std::filesystem::temp_directory_path() / ("tq-scan-" + std::to_string(::getpid()))).string();
  const int rc = std::system(
      (std::string(TISSUEQ_BIN) + " can scan " + args + " >/dev/null 2>" + err).c_str());
  Outcome o;
  o.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  o.err = ss.str();
  std::filesystem::remove(err);
  return o;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(CanScanCli, MissingInterfaceIsOneLineAndExit1) {
  const Outcome o = run("--iface nonexistent0 --json /tmp/never-written-by-tq-scan.json");
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_EQ(o.err.rfind("tissueq: can scan: nonexistent0: ", 0), 0u) << o.err;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never-written-by-tq-scan.json"));
}

TEST(CanScanCli, BadOptionsExit2) {
  for (const char* args :
       {"", "--iface vcan0 --nodes 0-3", "--iface vcan0 --nodes 5-2", "--iface vcan0 --nodes x",
        "--iface vcan0 --timeout-ms 0", "--iface vcan0 --listen-ms -1", "--iface vcan0 --bogus"}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_EQ(lines(o.err), 1) << args << ": " << o.err;
  }
  const Outcome sim =
      run("--iface vcan0 --config " + std::string(TISSUEQ_SOURCE_DIR) + "/configs/sim-c1.yaml");
  EXPECT_EQ(sim.code, 2) << sim.err;
  EXPECT_NE(sim.err.find("has arm backend sim"), std::string::npos) << sim.err;
}
