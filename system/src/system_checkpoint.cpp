// System's checkpoints (system.hpp, SystemOptions::checkpoint / ::resume): the
// cycle's CheckpointTap copies the learner's state at each episode's end; the
// file is written here, on run()'s thread, while "tq-rt" goes on.
#include <chrono>
#include <stdexcept>

#include "system_parts.hpp"

namespace tissueq::system {

void System::Parts::open_checkpoint() {
  const bool wanted = !options.checkpoint.empty() || !options.resume.empty();
  if (!wanted) return;
  if (!train)
    throw std::runtime_error(config.source +
                             ": policy.mode: checkpoints and --resume need mode train");
  fingerprint = checkpoint_fingerprint({config.source, config.scene}, "run", options.binary_id);
  if (options.resume.empty()) return;
  resume_from = std::make_unique<TrainingCheckpoint>(load_checkpoint(options.resume, fingerprint));
  learner->restore(resume_from->state.learner);
  result.rows = resume_from->rows;
  result.resumed_from = options.resume;
  result.checkpoint_episode = resume_from->episode();
}

void System::Parts::wire_checkpoint() {
  if (options.checkpoint.empty() && !resume_from) return;
  if (resume_from && !controller->resume(resume_from->state.progress).is_ok())
    throw std::runtime_error(options.resume + ": episode " +
                             std::to_string(resume_from->episode()) +
                             " is not inside this training's budget");
  if (options.checkpoint.empty()) return;
  checkpoints = std::make_unique<CheckpointTap>(*learner);
  controller->set_episode_observer(checkpoints.get());
  result.checkpoint_path = options.checkpoint;
}

void System::Parts::poll_checkpoint(SystemObserver* observer) {
  // The snapshot first: every record of its episodes was pushed before it was
  // published, so the drain below has them all.
  EpisodeSnapshot snap;
  const bool fresh = checkpoints != nullptr && checkpoints->take(snap);
  control::DecisionRecord rec;
  while (records->pop(rec)) result.rows.push_back(rec);
  if (!fresh) return;
  if (observer != nullptr) observer->checkpointing(snap.progress.episode);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    save_checkpoint(options.checkpoint, checkpoint_of(snap, result.rows, fingerprint));
    result.checkpoint_episode = snap.progress.episode;
    result.checkpoint_error.clear();
  } catch (const std::exception& e) {
    result.checkpoint_error = e.what();
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (ms > result.checkpoint_write_ms_max) result.checkpoint_write_ms_max = ms;
}

}  // namespace tissueq::system
