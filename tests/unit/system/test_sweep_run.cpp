// The sweep's children (system::run_sweep) with a shell script standing in
// for the tissueq binary: what a scene file says makes a step fail, hang or
// write its summary. Failures to run are records of their own; a re-run
// reuses only matching records; a stop is forwarded and its runs are missing;
// children die with a SIGKILLed sweep (PR_SET_PDEATHSIG).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tissueq/system/sweep.hpp"

namespace tissueq::system {
namespace {

namespace fs = std::filesystem;

// tissueq's stand-in: `$0 CMD ... --scene S ... --out D`. S's text decides:
// "fail-CMD" exits 1 with a tissueq-like line, "hang-CMD" writes its pid to
// S.pid and sleeps; else D/summary.json. Each call is appended to S.calls.
const char* kFakeTissueq = R"SH(#!/bin/sh
cmd=$1; shift
while [ $# -gt 0 ]; do
  case "$1" in --out) out=$2; shift;; --scene) scene=$2; shift;; esac; shift
done
echo "$cmd" >> "$scene.calls"
case "$(cat "$scene")" in *fail-$cmd*) echo "tissueq: $scene:3: tissue.nodes: bad" >&2; exit 1;; esac
case "$(cat "$scene")" in *hang-$cmd*) echo $$ >> "$scene.pid"; exec sleep 60;; esac
mkdir -p "$out"
if [ "$cmd" = train ]; then echo '{"partial": false, "wall_s": 1.5}' > "$out/summary.json"
else echo '{"partial": false, "success": true, "final_error_px": 10, "actions": 12, "actions_to_success": 7, "occluded": 0}' > "$out/summary.json"
fi
)SH";

class SweepRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_sweeprun_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    fake_ = dir_ / "fake-tissueq";
    std::ofstream(fake_) << kFakeTissueq;
    fs::permissions(fake_, fs::perms::owner_all);
    opts_.program = fake_.string();
    opts_.revision = "abc1234";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string scene(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << text;
    return p.string();
  }
  std::vector<SweepRun> plan(const std::vector<std::string>& scenes,
                             std::vector<std::uint64_t> seeds, bool baselines = false) {
    auto r = plan_sweep({scenes, std::move(seeds), baselines, dir_ / "out"});
    EXPECT_TRUE(std::holds_alternative<std::vector<SweepRun>>(r));
    return std::get<std::vector<SweepRun>>(r);
  }
  std::vector<RunRecord> run(const std::vector<SweepRun>& runs) {
    auto r = run_sweep(runs, opts_);
    if (auto* e = std::get_if<SweepError>(&r)) ADD_FAILURE() << e->message;
    return std::get<std::vector<RunRecord>>(r);
  }
  int calls(const std::string& scene_file) {
    std::ifstream in(scene_file + ".calls");
    int n = 0;
    for (std::string l; std::getline(in, l);) ++n;
    return n;
  }
  fs::path dir_, fake_;
  SweepRunOptions opts_;
};

TEST_F(SweepRunTest, AChildThatFailsIsAFailedRunNamedWithItsLastLine) {
  const auto runs = plan({scene("good", "ok"), scene("bad", "fail-train")}, {1, 2});
  const auto recs = run(runs);
  ASSERT_EQ(recs.size(), 4u);
  EXPECT_EQ(recs[0].outcome, RunOutcome::measured);
  EXPECT_EQ(recs[1].outcome, RunOutcome::measured);
  EXPECT_EQ(recs[2].outcome, RunOutcome::failed);
  EXPECT_EQ(recs[2].failure,
            "train: exit 1: tissueq: " + (dir_ / "bad.yaml").string() + ":3: tissue.nodes: bad");
  EXPECT_TRUE(fs::exists(runs[2].dir / "run.json"));
  const SweepTables t = tabulate_sweep(runs, recs);
  EXPECT_EQ(t.counts.failed, 2u);
  EXPECT_NE(t.md.find("| bad | qlearning | - |"), std::string::npos) << t.md;
}

TEST_F(SweepRunTest, AProgramThatCannotStartIsAFailedRun) {
  const auto runs = plan({scene("good", "ok")}, {1});
  opts_.program = (dir_ / "no-such-binary").string();
  const auto recs = run(runs);
  EXPECT_EQ(recs[0].outcome, RunOutcome::failed);
  EXPECT_EQ(recs[0].failure, "train: exit 127: sweep: cannot run the child program");
}

TEST_F(SweepRunTest, AReRunReusesMatchingRecordsAndRedoesStaleOnes) {
  const std::string a = scene("a", "ok"), b = scene("b", "ok");
  run(plan({a, b}, {1}));
  EXPECT_EQ(calls(a), 2);  // train + test
  // Unchanged: reused, no child at all.
  auto recs = run(plan({a, b}, {1}));
  EXPECT_TRUE(recs[0].resumed && recs[1].resumed);
  EXPECT_EQ(calls(a), 2);
  // b became invalid: its old results are never shown, the run is redone.
  scene("b", "fail-train");
  recs = run(plan({a, b}, {1}));
  EXPECT_TRUE(recs[0].resumed);
  EXPECT_FALSE(recs[1].resumed);
  EXPECT_EQ(recs[1].outcome, RunOutcome::failed);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "b" / "qlearning" / "s1" / "test" / "summary.json"));
  // Another binary: every run redone.
  opts_.revision = "def5678";
  scene("b", "ok");
  recs = run(plan({a, b}, {1}));
  EXPECT_FALSE(recs[0].resumed);
  EXPECT_EQ(recs[1].outcome, RunOutcome::measured);
  EXPECT_EQ(calls(a), 4);
}

// The pids the hanging children wrote, once there are n of them (5 s at most).
std::vector<pid_t> pids(const std::string& file, std::size_t n = 1) {
  std::vector<pid_t> out;
  for (int i = 0; i < 500 && out.size() < n; ++i) {
    out.clear();
    std::ifstream in(file);
    for (pid_t p = 0; in >> p;) out.push_back(p);
    if (out.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return out;
}

TEST_F(SweepRunTest, AStopIsForwardedAndItsRunsAreMissing) {
  const std::string hang = scene("hang", "hang-train");
  const auto runs = plan({scene("ok", "ok"), hang}, {1, 2});
  opts_.jobs = 1;
  opts_.stop_requested = [&] { return fs::exists(hang + ".pid") ? SIGTERM : 0; };
  const auto t0 = std::chrono::steady_clock::now();
  const auto recs = run(runs);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_EQ(recs[0].outcome, RunOutcome::measured);
  EXPECT_EQ(recs[2].outcome, RunOutcome::missing);  // stopped
  EXPECT_EQ(recs[3].outcome, RunOutcome::missing);  // never started
  // Its run.json still says "started" (issue 18): no record, so it is redone.
  EXPECT_FALSE(read_record(runs[2].dir / "run.json").has_value());
  ASSERT_TRUE(read_started(runs[2].dir / "run.json").has_value());
  EXPECT_FALSE(fs::exists(runs[3].dir / "run.json"));
  const auto hung = pids(hang + ".pid");
  ASSERT_EQ(hung.size(), 1u);
  EXPECT_EQ(::kill(hung[0], 0), -1);  // gone (reaped by run_sweep)
  const SweepTables t = tabulate_sweep(runs, recs);
  EXPECT_EQ(t.counts.missing, 2u);
  EXPECT_EQ(t.counts.failed, 0u);
}

TEST_F(SweepRunTest, AChildThatIgnoresTheStopIsKilledAfterTheGrace) {
  const std::string hang = scene("hang", "hang-train");
  const auto runs = plan({hang}, {1});
  // SIGWINCH: a stop the child ignores (sleep's default), so only SIGKILL ends it.
  opts_.stop_requested = [&] { return fs::exists(hang + ".pid") ? SIGWINCH : 0; };
  opts_.stop_grace_s = 0.3;
  const auto recs = run(runs);
  EXPECT_EQ(recs[0].outcome, RunOutcome::missing);
}

TEST_F(SweepRunTest, ChildrenDieWithASweepKilledBySigkill) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // orphans come back to this test
  const std::string hang = scene("hang", "hang-train");
  const auto runs = plan({hang}, {1, 2});
  const pid_t sweep = ::fork();
  ASSERT_GE(sweep, 0);
  if (sweep == 0) {
    opts_.jobs = 2;
    (void)run_sweep(runs, opts_);
    ::_exit(0);
  }
  ASSERT_EQ(pids(hang + ".pid", 2).size(), 2u);  // both children running
  ASSERT_EQ(::kill(sweep, SIGKILL), 0);
  ASSERT_EQ(::waitpid(sweep, nullptr, 0), sweep);
  // Both children were reparented to this test: each must die of SIGKILL.
  for (int n = 0; n < 2; ++n) {
    int status = 0;
    pid_t p = 0;
    for (int i = 0; i < 500 && p == 0; ++i) {
      p = ::waitpid(-1, &status, WNOHANG);
      if (p == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_GT(p, 0) << "a child outlived the sweep";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  }
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
}

}  // namespace
}  // namespace tissueq::system
