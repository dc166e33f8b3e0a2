// The Slurm side of the sweep (system/sweep_slurm.hpp) without a Slurm:
// the batch script's lines, the job file's round trip, which runs are still
// to do, submission through a fake sbatch (and its refusals), and collection
// with a fake squeue: a "started" run whose job is active is running
// (missing), whose job has ended is failed with a record; no record is
// missing. tests/slurm/ runs the real thing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tissueq/system/sweep_slurm.hpp"

namespace tissueq::system {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SweepSlurmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tissueq_slurm_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    for (const char* s : {"a", "b"}) std::ofstream(dir_ / (std::string(s) + ".yaml")) << s;
    spec_.sweep = {
        {(dir_ / "a.yaml").string(), (dir_ / "b.yaml").string()}, {1, 2}, true, dir_ / "out"};
    spec_.seeds = "1-2";
    spec_.program = "/opt/tq/bin/tissueq";
    spec_.revision = "abc1234";
    spec_.runs_per_task = 5;
    // Fakes: sbatch prints a job id and keeps its arguments; squeue answers
    // RUNNING for job 7_0 and nothing (ended) for any other.
    tool("sbatch", "echo \"$@\" > " + (dir_ / "sbatch.args").string() + "; echo '42;tqtest'");
    tool("squeue", "case \"$3\" in 7_0) echo RUNNING;; esac; exit 0");
    spec_.sbatch = (dir_ / "sbatch").string();
    spec_.squeue = (dir_ / "squeue").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  void tool(const std::string& name, const std::string& body) {
    std::ofstream(dir_ / name) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(dir_ / name, fs::perms::owner_all);
  }
  std::vector<SweepRun> runs() {
    auto r = plan_sweep(spec_.sweep);
    EXPECT_TRUE(std::holds_alternative<std::vector<SweepRun>>(r));
    return std::get<std::vector<SweepRun>>(r);
  }
  fs::path dir_;
  SlurmJobSpec spec_;
};

TEST_F(SweepSlurmTest, TheBatchScriptIsAnArrayOfChunks) {
  SlurmJob job{spec_, {{0, 1}, {2}}, {}};
  job.spec.array_max = 3;
  job.spec.partition = "gpu";
  job.spec.time_limit_min = 90;
  job.spec.sbatch_extra = {"--account=lab"};
  const std::string s = sbatch_script(job);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const std::string& line : std::initializer_list<std::string>{
           "#SBATCH --array=0-1%3\n", "#SBATCH --time=90\n", "#SBATCH --partition=gpu\n",
           "#SBATCH --account=lab\n", "#SBATCH --cpus-per-task=1\n",
           "#SBATCH --output=" + spec_.sweep.out.string() + "/slurm/task-%A_%a.log\n",
           "exec '/opt/tq/bin/tissueq' sweep task '" + spec_.sweep.out.string() +
               "' --chunk \"$SLURM_ARRAY_TASK_ID\"\n"})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\nin:\n" << s;
  job.spec.array_max = 0;
  job.spec.partition = "";
  const std::string t = sbatch_script(job);
  EXPECT_NE(t.find("#SBATCH --array=0-1\n"), std::string::npos) << t;
  EXPECT_EQ(t.find("--partition"), std::string::npos);
}

TEST_F(SweepSlurmTest, SubmitWritesTheJobAndSkipsMeasuredRuns) {
  const auto all = runs();
  ASSERT_EQ(all.size(), 12u);  // 2 scenes x 2 seeds x 3 methods
  // One run already measured by this revision, one by another: only the first is skipped.
  for (const std::size_t i : {0u, 1u}) {
    fs::create_directories(all[i].dir);
    RunRecord rec;
    rec.outcome = RunOutcome::measured;
    rec.scene_hash = all[i].scene_hash;
    rec.git_revision = i == 0 ? "abc1234" : "old";
    ASSERT_FALSE(write_run_json(all[i], record_json(all[i], rec)).has_value());
  }
  auto r = submit_sweep(spec_);
  ASSERT_TRUE(std::holds_alternative<SlurmJob>(r)) << std::get<SweepError>(r).message;
  const SlurmJob& job = std::get<SlurmJob>(r);
  ASSERT_EQ(job.chunks.size(), 3u);  // 11 runs, 5 per task
  EXPECT_EQ(job.chunks[0].front(), 1u);
  EXPECT_EQ(job.chunks[2].size(), 1u);
  EXPECT_EQ(job.job_ids, std::vector<std::string>{"42"});
  EXPECT_EQ(slurp(dir_ / "sbatch.args"),
            "--parsable " + (spec_.sweep.out / "slurm" / "sweep.sbatch").string() + "\n");
  auto back = read_job(spec_.sweep.out);
  ASSERT_TRUE(std::holds_alternative<SlurmJob>(back));
  EXPECT_EQ(std::get<SlurmJob>(back).chunks, job.chunks);
  EXPECT_EQ(std::get<SlurmJob>(back).spec.seeds, "1-2");
  EXPECT_EQ(std::get<SlurmJob>(back).spec.program, "/opt/tq/bin/tissueq");
}

TEST_F(SweepSlurmTest, SubmitRefusesWhileAJobOfTheFolderIsActiveAndOddPaths) {
  SlurmJob old{spec_, {}, {"7_0"}};
  fs::create_directories(spec_.sweep.out / "slurm");
  ASSERT_FALSE(write_text_atomic(spec_.sweep.out / "slurm" / "job.json", job_json(old)));
  auto r = submit_sweep(spec_);
  ASSERT_TRUE(std::holds_alternative<SweepError>(r));
  EXPECT_NE(std::get<SweepError>(r).message.find("Slurm job 7_0 of this folder is still queued"),
            std::string::npos)
      << std::get<SweepError>(r).message;
  spec_.sweep.out = dir_ / "with space";
  r = submit_sweep(spec_);
  ASSERT_TRUE(std::holds_alternative<SweepError>(r));
  EXPECT_EQ(std::get<SweepError>(r).message.rfind("--out: '", 0), 0u);
  spec_.sweep.out = dir_ / "out2";
  spec_.sbatch = (dir_ / "no-such-sbatch").string();
  r = submit_sweep(spec_);
  ASSERT_TRUE(std::holds_alternative<SweepError>(r));
  EXPECT_NE(std::get<SweepError>(r).message.find("cannot run"), std::string::npos);
}

TEST_F(SweepSlurmTest, CollectTellsRunningKilledMeasuredAndMissingApart) {
  auto r = submit_sweep(spec_);
  ASSERT_TRUE(std::holds_alternative<SlurmJob>(r));
  const auto all = runs();
  for (const std::size_t i : {0u, 1u, 2u}) fs::create_directories(all[i].dir);
  RunRecord done;
  done.outcome = RunOutcome::measured;
  done.scene_hash = all[0].scene_hash;
  done.git_revision = "abc1234";
  ASSERT_FALSE(write_run_json(all[0], record_json(all[0], done)));
  ASSERT_FALSE(write_run_json(all[1], started_json(all[1], {"slurm job 7_0", "7_0", 1})));
  ASSERT_FALSE(write_run_json(all[2], started_json(all[2], {"slurm job 8_1", "8_1", 1})));
  auto c = collect_sweep(spec_.sweep.out);
  ASSERT_TRUE(std::holds_alternative<Collected>(c)) << std::get<SweepError>(c).message;
  const Collected& got = std::get<Collected>(c);
  EXPECT_EQ(got.records[0].outcome, RunOutcome::measured);
  EXPECT_EQ(got.records[1].outcome, RunOutcome::missing);  // job 7_0 still running
  EXPECT_EQ(got.records[2].outcome, RunOutcome::failed);   // job 8_1 ended: killed
  EXPECT_EQ(got.records[2].failure.rfind("started by slurm job 8_1 at 1970-01-01T00:00:01Z, no end "
                                         "record: killed",
                                         0),
            0u)
      << got.records[2].failure;
  EXPECT_EQ(got.records[3].outcome, RunOutcome::missing);  // never started
  EXPECT_EQ(got.running, 1u);
  EXPECT_EQ(got.killed, 1u);
  // The killed run's record is now "failed" on disk (redone by a resubmission).
  const auto rec = read_record(all[2].dir / "run.json");
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->outcome, RunOutcome::failed);
  EXPECT_FALSE(record_matches(all[2], *rec, "abc1234"));
}

TEST_F(SweepSlurmTest, AnUnreadableJobFileAndABadChunkAreErrors) {
  auto c = collect_sweep(dir_ / "nothing");
  ASSERT_TRUE(std::holds_alternative<SweepError>(c));
  EXPECT_NE(std::get<SweepError>(c).message.find("not a --slurm sweep folder"), std::string::npos);
  ASSERT_TRUE(std::holds_alternative<SlurmJob>(submit_sweep(spec_)));
  auto k = run_chunk(spec_.sweep.out, 9, {});
  ASSERT_TRUE(std::holds_alternative<SweepError>(k));
  EXPECT_EQ(std::get<SweepError>(k).message, "--chunk: 9 is not one of the job's 3 chunks");
}

}  // namespace
}  // namespace tissueq::system
