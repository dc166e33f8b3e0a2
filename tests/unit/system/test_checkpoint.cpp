// system/checkpoint.hpp: the file round-trips exactly, every damaged or
// foreign file is refused with one line naming it, the prefix of records
// belongs to the snapshot's episodes, and the cycle's copy allocates nothing.
#include "tissueq/system/checkpoint.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "alloc_guard.hpp"

namespace fs = std::filesystem;
using namespace tissueq;

namespace {

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("tq_ckpt_" + std::to_string(::getpid()) + "_" + name);
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const fs::path& p, std::uint64_t fp) {
  try {
    system::load_checkpoint(p, fp);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

system::TrainingCheckpoint sample() {
  learning::LearnerConfig lc;
  lc.seed = 9;
  learning::QLearner learner(lc);
  system::EpisodeSnapshot snap;
  snap.learner = learner.snapshot();
  snap.progress.episode = 2;
  snap.progress.t_ns = 123'456'789;
  snap.progress.summary.decisions = 40;
  snap.session.frames = 41;
  std::vector<control::DecisionRecord> rows(50);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].episode = static_cast<int>(i / 20);  // 20 per episode: 0, 1, then 2 under way
    rows[i].reward = 0.001 * static_cast<double>(i);
  }
  return system::checkpoint_of(snap, rows, 0x1234);
}

TEST(Checkpoint, KeepsOnlyTheRecordsOfItsEpisodesAndRoundTrips) {
  const auto cp = sample();
  ASSERT_EQ(cp.rows.size(), 40u);  // episodes 0 and 1
  const fs::path p = temp("rt.bin");
  system::save_checkpoint(p, cp);
  const auto back = system::load_checkpoint(p, 0x1234);
  EXPECT_EQ(back.episode(), 2);
  EXPECT_EQ(back.state.progress.t_ns, 123'456'789);
  EXPECT_EQ(back.state.session.frames, 41u);
  EXPECT_EQ(std::memcmp(&back.state.learner.w, &cp.state.learner.w, sizeof cp.state.learner.w), 0);
  EXPECT_EQ(back.state.learner.rng, cp.state.learner.rng);
  ASSERT_EQ(back.rows.size(), 40u);
  EXPECT_EQ(back.rows[39].reward, cp.rows[39].reward);
  fs::remove(p);
}

TEST(Checkpoint, RefusesForeignDamagedAndTruncatedFilesInOneLine) {
  const fs::path p = temp("bad.bin");
  system::save_checkpoint(p, sample());
  const std::string good = bytes_of(p);
  EXPECT_NE(error_of(p, 0x9999).find(p.string() + ": written for another scene, configuration"),
            std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 1);
  std::ofstream(p, std::ios::binary) << flipped;
  EXPECT_NE(error_of(p, 0x1234).find("corrupt checkpoint (checksum)"), std::string::npos);
  std::ofstream(p, std::ios::binary) << good.substr(0, good.size() - 100);
  EXPECT_NE(error_of(p, 0x1234).find("corrupt"), std::string::npos);
  std::ofstream(p, std::ios::binary) << "{\"weights\": []}";
  EXPECT_EQ(error_of(p, 0x1234), p.string() + ": not a tissueq checkpoint");
  fs::remove(p);
  EXPECT_NE(error_of(p, 0x1234).find(p.string() + ": cannot read the checkpoint"),
            std::string::npos);
  for (const std::string& e : {error_of(p, 1)}) EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Checkpoint, FingerprintCoversFilesSettingsAndBinary) {
  const fs::path a = temp("a.yaml");
  std::ofstream(a) << "name: a\n";
  const auto f = system::checkpoint_fingerprint({a.string()}, "seed=1", "rev1");
  EXPECT_EQ(f, system::checkpoint_fingerprint({a.string()}, "seed=1", "rev1"));
  EXPECT_NE(f, system::checkpoint_fingerprint({a.string()}, "seed=2", "rev1"));
  EXPECT_NE(f, system::checkpoint_fingerprint({a.string()}, "seed=1", "rev2"));
  std::ofstream(a) << "name: b\n";
  EXPECT_NE(f, system::checkpoint_fingerprint({a.string()}, "seed=1", "rev1"));
  fs::remove(a);
}

TEST(Checkpoint, TheCyclesCopyAllocatesNothing) {
  learning::QLearner learner;
  system::CheckpointTap tap(learner);
  control::ControllerProgress p;
  p.episode = 1;
  {
    test::AllocGuard g;
    for (int i = 0; i < 100; ++i) tap.episode_ended(p);
    EXPECT_EQ(g.count(), 0u);
  }
  system::EpisodeSnapshot out;
  ASSERT_TRUE(tap.take(out));
  EXPECT_EQ(out.progress.episode, 1);
  EXPECT_FALSE(tap.take(out));
}

}  // namespace
