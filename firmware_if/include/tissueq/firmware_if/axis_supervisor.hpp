#pragma once
// Master-side supervision of one CSP axis, cycle by cycle: the newest TPDO1
// feedback, missing TPDOs, heartbeat loss, EMCY and drive fault. It says what
// is wrong; the caller (the CAN hal::Arm backend) decides on the safe stop.
// Pure: time comes in as `now_us`; noexcept, no allocation, real-time safe.
#include <cstdint>

#include "tissueq/firmware_if/cia402.hpp"
#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/master.hpp"
#include "tissueq/firmware_if/pdo_layout.hpp"

namespace tissueq::firmware_if {

enum class AxisHealth : std::uint8_t {
  kOk,               // feedback this cycle, heartbeat alive, no EMCY, not in fault
  kMissingFeedback,  // more than `max_missed` cycles in a row without a valid TPDO1
  kHeartbeatLost,    // the drive's heartbeat stopped (after having been seen)
  kEmcy,             // an EMCY with a non-zero code arrived (latched until clear())
  kDriveFault,       // the statusword says fault / fault reaction active
};
const char* to_string(AxisHealth h) noexcept;

class AxisSupervisor {
 public:
  // `max_missed`: consecutive cycles without TPDO1 that are tolerated (0 = none).
  // The feedback TPDO is TPDO1 in the default layout until set_feedback_layout().
  void configure(std::uint8_t node, std::uint32_t heartbeat_timeout_us,
                 std::uint8_t max_missed) noexcept;
  // The feedback PDO as the drive maps it (its COB-ID, statusword and position
  // actual offsets). Set-up only.
  void set_feedback_layout(const PdoLayout& l) noexcept { layout_ = l; }
  const PdoLayout& feedback_layout() const noexcept { return layout_; }
  // Feed every received frame; frames of other nodes are ignored. A feedback
  // TPDO of this node that does not decode counts as no feedback (and in malformed()).
  void on_frame(const CanFrame& f, std::uint64_t now_us) noexcept;
  // Call once per servo cycle after the TPDO window; the worst problem, in the
  // order EMCY, drive fault, heartbeat lost, missing feedback.
  AxisHealth end_cycle(std::uint64_t now_us) noexcept;
  // Forget a latched EMCY and the missed-cycle count (after a fault reset).
  void clear() noexcept;

  bool has_feedback() const noexcept { return has_feedback_; }
  const CspFeedback& feedback() const noexcept { return feedback_; }
  DriveState state() const noexcept { return decode_state(feedback_.statusword); }
  std::uint16_t emcy_code() const noexcept { return emcy_code_; }
  std::uint32_t missed_in_a_row() const noexcept { return missed_; }
  std::uint32_t malformed() const noexcept { return malformed_; }
  const HeartbeatMonitor& heartbeat() const noexcept { return heartbeat_; }

 private:
  std::uint8_t node_ = 0;
  std::uint8_t max_missed_ = 0;
  HeartbeatMonitor heartbeat_{};
  PdoLayout layout_{};
  CspFeedback feedback_{};
  bool has_feedback_ = false;
  bool fresh_ = false;
  std::uint32_t missed_ = 0;
  std::uint32_t malformed_ = 0;
  bool emcy_latched_ = false;
  std::uint16_t emcy_code_ = 0;
};

}  // namespace tissueq::firmware_if
