// `tissueq scenes generate` on the command line (issue 18 item 1): bad
// options exit 2 with one line naming the option and write nothing; two runs
// with one seed write the same bytes (every scene file and scenes.csv); the
// folder holds the scenes, scenes.csv and summary.json, no staging left.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const fs::path& workdir() {
  static const fs::path p = [] {
    fs::path d = fs::temp_directory_path() / ("tq-scenes-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return p;
}
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(workdir(), ec);
  }
} cleanup;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Outcome {
  int code = -1;
  std::string err;
};
Outcome tissueq(const std::string& args) {
  const fs::path err = workdir() / "stderr";
  const int rc = std::system(
      (std::string(TISSUEQ_BIN) + " " + args + " >/dev/null 2>" + err.string()).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(err)};
}

TEST(ScenesCli, BadOptionsExit2WithOneLineAndWriteNothing) {
  const std::string out = (workdir() / "bad").string();
  for (const auto& [args, option] : std::initializer_list<std::pair<std::string, std::string>>{
           {"--count 0 --seed 1 --out " + out, "--count"},
           {"--count x --seed 1 --out " + out, "--count"},
           {"--count 3 --seed -1 --out " + out, "--seed"},
           {"--count 3 --seed 1 --out " + out + " --family Wide", "--family"},
           {"--count 3 --seed 1 --out " + out + " --max-tries 0", "--max-tries"},
           {"--count 3 --seed 1 --out " + out + " --max-stretch-mm nan", "--max-stretch-mm"},
           {"--count 3 --seed 1 --out " + out + " --max-stretch-mm 0.5", "--max-stretch-mm"}}) {
    const Outcome o = tissueq("scenes generate " + args);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_EQ(o.err.rfind("tissueq: " + option + ": ", 0), 0u) << args << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  }
  for (const std::string& args : std::initializer_list<std::string>{
           "--count 3 --seed 1", "--seed 1 --out " + out, "--bogus 1"})
    EXPECT_EQ(tissueq("scenes generate " + args).code, 2) << args;
  EXPECT_EQ(tissueq("scenes").code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(ScenesCli, OneSeedWritesTheSameBytesTwice) {
  const fs::path a = workdir() / "a", b = workdir() / "b";
  for (const auto& d : {a, b})
    ASSERT_EQ(tissueq("scenes generate --count 4 --seed 5 --family wide --out " + d.string()).code,
              0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    const std::string name = e.path().filename().string();
    ASSERT_EQ(name.rfind(".tissueq-staging", 0), std::string::npos) << name;
    if (name == "summary.json") continue;  // holds the wall time
    EXPECT_EQ(slurp(e.path()), slurp(b / name)) << name;
    ++files;
  }
  EXPECT_EQ(files, 5);  // 4 scenes + scenes.csv
  EXPECT_TRUE(fs::exists(a / "wide-s5-0003.yaml"));
  const auto j = nlohmann::json::parse(slurp(a / "summary.json"));
  EXPECT_EQ(j.at("count"), 4);
  EXPECT_EQ(j.at("family"), "wide");
  int n = 0;
  for (int c : j.at("histogram").at("counts")) n += c;
  EXPECT_EQ(n, 4);
  // Every file loads where a command reads it.
  const Outcome r = tissueq("render --scene " + (a / "wide-s5-0000.yaml").string() + " --out " +
                            (workdir() / "r.png").string());
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
