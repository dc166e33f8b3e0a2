#pragma once
// The grasper arm: two graspers moving in a plane parallel to and above the tissue.
//
// Life cycle (as ros2_control): configure() may allocate and block; everything
// else is the cycle path and is real-time safe in every backend: bounded time,
// no allocation, no exceptions, no blocking I/O.
//
// Return contract of each method:
//   ok        the call did what it says
//   error     it did not, the arm is still safe; the reason says why
//   fail_safe the arm is unsafe or lost (heartbeat, bus-off, drive fault, EMCY):
//             the caller must call quick_stop() and hold; the backend has already
//             stopped what it could.
#include "tissueq/hal/types.hpp"
#include "tissueq/rt/status.hpp"

namespace tissueq::hal {

class Arm {
 public:
  virtual ~Arm() = default;

  // Brings the axes to their operational state with their target set to their
  // actual position (nothing jumps). Real-time safe: no; may take seconds.
  // ok: every axis enabled. error(kTimeout|kDeviceFault|...): not all enabled.
  virtual rt::Status enable() noexcept = 0;

  // Disables every axis (power off the motors). Real-time safe: no.
  // ok: every axis acknowledged. error: some did not (reason says which kind).
  virtual rt::Status disable() noexcept = 0;

  // Stops every axis as fast as allowed and holds. Real-time safe: yes.
  // ok: the stop was commanded. error(kIoError): it could not be sent (the
  // backend then relies on the drives' own heartbeat-loss reaction).
  virtual rt::Status quick_stop() noexcept = 0;

  // Collects this cycle's feedback into `out`. Real-time safe: yes.
  // ok: fresh feedback for every axis. error(kMissingFeedback|kWouldBlock):
  // some feedback is missing this cycle (out holds the last known values,
  // AxisState::feedback_fresh says which). fail_safe: see above.
  virtual rt::Status read(ArmState& out) noexcept = 0;

  // Sends the setpoints of this cycle. Real-time safe: yes.
  // ok: sent. error(kNotEnabled): the arm is not enabled, nothing sent.
  // error(kWouldBlock): back-pressure, nothing sent, retry next cycle.
  // fail_safe: see above.
  virtual rt::Status write(const ArmCommand& cmd) noexcept = 0;
};

}  // namespace tissueq::hal
