// libFuzzer: the master side (SDO client, start-up sequencer, heartbeat
// monitor, CiA 402 enable sequencer, axis supervisor) fed arbitrary frames and statuswords.
#include <array>
#include <cstdlib>

#include "fuzz_frame.hpp"
#include "tissueq/firmware_if/axis_supervisor.hpp"
#include "tissueq/firmware_if/master.hpp"

namespace fi = tissueq::firmware_if;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::array<fi::SdoStep, fi::kCspSetupSteps> plan{};
  if (fi::build_csp_setup(1, fi::CspSetup{}, plan.data(), plan.size()) != fi::kCspSetupSteps) {
    std::abort();
  }
  fi::SdoSequencer seq(1000);
  seq.start(1, plan.data(), plan.size());
  // The same plan with the tolerant flags of hal_can's start-up: every step
  // optional / refusal-tolerated, the PDO steps grouped (1..7, 8..14).
  std::array<fi::SdoStep, fi::kCspSetupSteps> tolerant = plan;
  for (std::size_t i = 0; i < tolerant.size(); ++i) {
    tolerant[i].flags = fi::step_flag::kOptional | fi::step_flag::kRefusalOk;
    tolerant[i].group = i >= 1 && i <= 7 ? 1 : (i >= 8 && i <= 14 ? 2 : 0);
  }
  fi::SdoSequencer tol(1000);
  tol.start(1, tolerant.data(), tolerant.size());
  fi::HeartbeatMonitor hb;
  hb.configure(1, 5000);
  fi::EnableSequencer en;
  fi::AxisSupervisor axis;
  axis.configure(1, 5000, 1);
  std::uint64_t now = 0;
  fi::CanFrame tx;
  bool send = false;
  (void)seq.step(nullptr, now, tx, send);
  for (std::size_t off = 0; off + tissueq::fuzz::kFrameBytes <= size && off < 12 * 256;
       off += tissueq::fuzz::kFrameBytes) {
    fi::CanFrame f = tissueq::fuzz::frame_from(data + off);
    if ((data[off] & 0x03) == 0) f.id = 0x581;  // mostly answers from node 1
    now += data[off + 1] * 20u;
    const auto st = seq.step(&f, now, tx, send);
    if (send && tx.id != 0x601) std::abort();  // requests only ever go to node 1
    const auto tt = tol.step(&f, now, tx, send);
    if (send && tx.id != 0x601) std::abort();
    for (std::size_t i = 1; i < tolerant.size(); ++i) {
      // A step skipped with its group follows a skipped step of that group.
      if (tol.outcome(i) == fi::StepOutcome::kSkipped &&
          (tolerant[i].group == 0 || tolerant[i - 1].group != tolerant[i].group ||
           tol.outcome(i - 1) == fi::StepOutcome::kDone ||
           tol.outcome(i - 1) == fi::StepOutcome::kPending))
        std::abort();
    }
    if (tt == fi::SdoSequencer::State::kFailed && tol.failed_step() >= tolerant.size())
      std::abort();
    if (st == fi::SdoSequencer::State::kFailed && seq.failed_step() >= plan.size()) std::abort();
    (void)hb.on_frame(f, now);
    (void)hb.lost(now);
    axis.on_frame(f, now);
    if ((data[off + 2] & 0x0F) == 0) {
      const fi::AxisHealth h = axis.end_cycle(now);
      if (static_cast<int>(h) > static_cast<int>(fi::AxisHealth::kDriveFault)) std::abort();
    }
    const std::uint16_t sw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    const std::uint16_t cw = en.next(sw, (f.data[2] & 1) != 0);
    if ((cw & 0xFF70) != 0) std::abort();  // only bits 0..3 and 7 are ever commanded
  }
  return 0;
}
