#pragma once
// A generic hal::Arm decorator: forwards every call to an inner arm and
// publishes each ArmState that read() fills (whatever its status) into an
// rt::LatestMailbox. `tissueq run` with arm can uses it so that a simulated
// plant (hal_sim::PlantThread, GrasperSource::kArmState) follows the real
// arm's measured positions; any other watcher of the arm can take the same
// mailbox. Real-time safe exactly as the inner arm is (the publish is one copy
// and one atomic exchange, never blocking, never allocating). Not thread-safe
// beyond that: one thread owns the tap and its inner arm; the mailbox has one
// reader thread.
#include "tissueq/hal/arm.hpp"
#include "tissueq/rt/mailbox.hpp"

namespace tissueq::hal {

class ArmStateTap final : public Arm {
 public:
  // `out`: where each read state goes (nullptr: nowhere, the tap only keeps
  // last()). `inner` and `out` must outlive the tap.
  ArmStateTap(Arm& inner, rt::LatestMailbox<ArmState>* out) noexcept : inner_(inner), out_(out) {}

  // Each of these returns the inner arm's status unchanged (see arm.hpp);
  // real-time safe as the inner arm's call is.
  rt::Status enable() noexcept override { return inner_.enable(); }
  rt::Status disable() noexcept override { return inner_.disable(); }
  rt::Status quick_stop() noexcept override { return inner_.quick_stop(); }
  rt::Status write(const ArmCommand& cmd) noexcept override { return inner_.write(cmd); }
  // The inner arm's read(); then `out` (whatever the status: the inner arm
  // fills it with the last known values on error and fail-safe) is kept as
  // last() and published. Real-time safe as the inner read() is.
  rt::Status read(ArmState& out) noexcept override {
    const rt::Status st = inner_.read(out);
    last_ = out;
    has_state_ = true;
    if (out_ != nullptr) out_->publish(out);
    return st;
  }

  // The state the last read() filled (for the cycle's own use, e.g. where an
  // episode starts); has_state() is false before the first read().
  const ArmState& last() const noexcept { return last_; }
  bool has_state() const noexcept { return has_state_; }

 private:
  Arm& inner_;
  rt::LatestMailbox<ArmState>* out_;
  ArmState last_{};
  bool has_state_ = false;
};

}  // namespace tissueq::hal
