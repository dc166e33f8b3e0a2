#pragma once
// Training checkpoints (issue 15, item 2): after every whole training episode
// `tissueq train` (lockstep SimSession) and `tissueq run` in train mode
// (System) write one file that holds everything that decides the rest of the
// run: the learner's weights, exploration stream and schedule point (epsilon
// and the cyclical learning rate are functions of it), the controller's
// episode index, summary and safety counters, the time the episode ended, the
// session's frame counters and the decision records so far. Resuming from it
// continues the run; in the lockstep simulator the result (train.csv,
// policy.json) is byte-identical to an uninterrupted run (docs/run.md,
// "Checkpoints and resume").
//
// Real-time split: the cycle only copies fixed-size state (CheckpointTap, a
// control::EpisodeObserver publishing through a LatestMailbox); the file is
// written by a non-real-time thread (the lockstep loop between chunks, the
// System's drain loop). save/load allocate and throw std::runtime_error with
// one line naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tissueq/control/controller.hpp"
#include "tissueq/control/decision_record.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/rt/mailbox.hpp"

namespace tissueq::system {

class SimSession;

// The lockstep session's frame counters (summary.json's frames, region_frames).
struct SessionCounters {
  std::uint64_t frames = 0;
  std::uint64_t region_frames = 0;
  std::uint64_t tracker_errors = 0;
};

// What the cycle copies at the end of an episode. Fixed-size, no heap.
struct EpisodeSnapshot {
  control::ControllerProgress progress;
  learning::LearnerState learner;
  SessionCounters session;
};

struct TrainingCheckpoint {
  std::uint64_t fingerprint = 0;  // of the scene, the settings and the binary
  EpisodeSnapshot state;
  std::vector<control::DecisionRecord> rows;  // every record of episodes < state.progress.episode
  int episode() const noexcept { return state.progress.episode; }
};

// The episode observer of a training: copies the learner's state (and the
// session's counters, when given: lockstep only, same thread) into a mailbox.
// episode_ended is real-time safe; take() is for the one non-real-time reader.
class CheckpointTap final : public control::EpisodeObserver {
 public:
  explicit CheckpointTap(const learning::QLearner& learner,
                         const SimSession* session = nullptr) noexcept
      : learner_(learner), session_(session) {}
  void episode_ended(const control::ControllerProgress& progress) noexcept override;
  // The newest snapshot since the last take; false if none.
  bool take(EpisodeSnapshot& out) noexcept { return box_.take(out); }

 private:
  const learning::QLearner& learner_;
  const SimSession* session_;
  rt::LatestMailbox<EpisodeSnapshot> box_;
};

// FNV-1a 64 over the format version, the record sizes, the bytes of each file
// in `files` and `settings` (the options that shape the run) and `binary`
// (the build's revision). Throws naming a file it cannot read.
std::uint64_t checkpoint_fingerprint(const std::vector<std::string>& files,
                                     std::string_view settings, std::string_view binary);

// The checkpoint of `snap` with the prefix of `rows` that belongs to it.
TrainingCheckpoint checkpoint_of(const EpisodeSnapshot& snap,
                                 const std::vector<control::DecisionRecord>& rows,
                                 std::uint64_t fingerprint);

// Writes atomically (temporary name, fsync, rename). Throws
// "<path>: write failed: <OS error>".
void save_checkpoint(const std::filesystem::path& path, const TrainingCheckpoint& cp);

// Reads and checks (magic, format, sizes, checksum, fingerprint). Throws one
// line naming the file: cannot read / not a tissueq checkpoint / truncated or
// corrupt / written by another build / written for another scene,
// configuration or binary.
TrainingCheckpoint load_checkpoint(const std::filesystem::path& path,
                                   std::uint64_t expected_fingerprint);

// Lockstep resume: the learner, the controller (after configure()), the
// session's counters and its clock (one period after the episode's end) take
// the checkpoint's state. Throws when the controller refuses it.
void resume_session(const TrainingCheckpoint& cp, SimSession& session,
                    control::Controller& controller, learning::QLearner& learner,
                    std::int64_t period_ns);

}  // namespace tissueq::system
