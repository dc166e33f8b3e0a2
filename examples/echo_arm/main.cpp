// A robot program of one's own on the installed tissueq (find_package): EchoArm
// is a toy hal::Arm that logs every command it is sent and echoes it back as
// its feedback. tissueq::system runs the trained policy's closed loop with it
// on the realtime executor; the simulated camera watches a tissue whose
// graspers follow the arm's feedback (as it would watch a real arm).
// Usage: echo_arm CONFIG POLICY   (CONFIG: a `tissueq run` config, camera sim)
#include <cstdio>
#include <exception>

#include "tissueq/hal/arm.hpp"
#include "tissueq/rt/clock.hpp"
#include "tissueq/rt/log_ring.hpp"
#include "tissueq/system/run_config.hpp"
#include "tissueq/system/system.hpp"

namespace tq = tissueq;

class EchoArm final : public tq::hal::Arm {
 public:
  // The cycle may not print: commands go into a wait-free ring, printed later.
  tq::rt::LogRing<tq::hal::ArmCommand, 1024> log;

  void place(const std::array<tq::hal::Vec2, tq::rt::kGraspers>& at) { state_.position_m = at; }
  tq::rt::Status enable() noexcept override { return set_enabled(true); }
  tq::rt::Status disable() noexcept override { return set_enabled(false); }
  tq::rt::Status quick_stop() noexcept override { return tq::rt::Status::ok(); }
  tq::rt::Status read(tq::hal::ArmState& out) noexcept override {
    state_.stamp_ns = tq::rt::MonotonicClock::read_ns();
    out = state_;
    return tq::rt::Status::ok();
  }
  tq::rt::Status write(const tq::hal::ArmCommand& cmd) noexcept override {
    if (!state_.axes[0].enabled) return tq::rt::Status::error(tq::rt::Reason::kNotEnabled);
    state_.position_m = cmd.position_m;  // an ideal servo: there at once
    if (writes_++ % 100 == 0) log.push(cmd);
    return tq::rt::Status::ok();
  }
  unsigned long writes() const { return writes_; }

 private:
  tq::rt::Status set_enabled(bool on) noexcept {
    for (auto& a : state_.axes) a = {on, false, false, true, 0};
    return tq::rt::Status::ok();
  }
  tq::hal::ArmState state_{};
  unsigned long writes_ = 0;
};

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: echo_arm CONFIG POLICY\n");
    return 2;
  }
  try {
    EchoArm arm;
    tq::system::SystemOptions opt;
    opt.policy = argv[2];
    opt.arm = &arm;  // replaces the config's arm
    tq::system::System sys(tq::system::load_run_config(argv[1]), opt);
    arm.place(sys.rest_pose());
    const tq::system::RunResult& r = sys.run();
    tq::hal::ArmCommand c;
    for (int i = 0; arm.log.pop(c); ++i)
      if (i % 10 == 0)
        std::printf("command: g1 (%.4f, %.4f) m\n", c.position_m[0].x, c.position_m[0].y);
    const tq::control::ControllerSummary& s = *r.summary;
    std::printf("echo_arm: %lu commands, %llu decisions, final error %.1f px, success %s\n",
                arm.writes(), static_cast<unsigned long long>(s.decisions), s.final_error_px,
                s.success ? "yes" : "no");
    return r.fail_safe() ? 3 : 0;  // 3: a safe stop ended the run (as `tissueq run`)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "echo_arm: %s\n", e.what());
    return 1;
  }
}
