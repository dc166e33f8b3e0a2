// Links the installed learner, executors and bring-up layer and runs them once:
// exit 0 only when the greedy action of a hand-made state, a lockstep run, a
// run configuration parsed by tissueq::system and a PNG encoded through the
// installed media module come out right.
#include <cstdio>
#include <vector>

#include "tissueq/control/lockstep_executor.hpp"
#include "tissueq/hal/video/media.hpp"
#include "tissueq/learning/q_learner.hpp"
#include "tissueq/system/run_config.hpp"

namespace {
struct Count final : tissueq::rt::CycleTask {
  int n = 0;
  tissueq::rt::CycleOutcome cycle(const tissueq::rt::CycleContext&) noexcept override {
    return ++n == 5 ? tissueq::rt::CycleOutcome::kFinished : tissueq::rt::CycleOutcome::kContinue;
  }
};
}  // namespace

int main() {
  using namespace tissueq;
  learning::QLearner q;
  learning::Weights w = learning::Weights::Zero();
  w(0) = 1.0;  // f1 = e_1x * a_1x: moving grasper 1 along +x pays when TTP 1 is left of its IDP
  q.set_weights(w);
  learning::State s;
  s.t[0] = {100, 100};
  s.d[0] = {150, 100};
  s.t[1] = s.d[1] = {200, 200};
  const int a = q.greedy(s);
  rt::SimClock clock;
  control::LockstepExecutor ex(clock, nullptr, 1000);
  Count task;
  const auto r = ex.run(task, 100);
  const system::RunConfig cfg = system::parse_run_config(
      "scene: s.yaml\narm: { backend: sim }\ncamera: { backend: sim }\n", "/robot/run.yaml");
  std::vector<std::uint8_t> png;
  hal::video::Media* media = hal::video::media();
  const bool encoded = media != nullptr &&
                       media->encode(".png", cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)), png) &&
                       png.size() > 8 && png[1] == 'P' && png[2] == 'N' && png[3] == 'G';
  std::printf("greedy action %d, lockstep cycles %llu, scene %s, png %zu bytes%s%s\n", a,
              static_cast<unsigned long long>(r.cycles), cfg.scene.c_str(), png.size(),
              media == nullptr ? ": " : "",
              media == nullptr ? hal::video::media_error().c_str() : "");
  return (a == learning::action_index(1, 0) && r.cycles == 5 && cfg.scene == "/robot/s.yaml" &&
          encoded)
             ? 0
             : 1;
}
