#pragma once
// BusScanner: the commissioning scan of a CANopen bus (`tissueq can scan`) as a
// pure state machine, like CanMaster: frames in through on_frame(), frames out
// through a firmware_if::Outbox, time as an argument. No socket, no clock, no
// allocation; every call is bounded and real-time safe (the scan itself is not
// a real-time job: its shell is cmd_can_scan.cpp).
//
// Phases: listen (boot-ups and heartbeats say who is there), probe (an SDO
// read of 0x1000 to each node of ScanOptions::nodes not heard yet, short
// timeout), read (per found node, one SDO at a time, several nodes at once:
// 0x1000, 0x1018:0..4, 0x1008 (segmented), 0x6502, 0x6060, 0x6061, 0x6041,
// 0x1017, 0x1016:0/1, 0x60C2:1/2, the PDO communication objects 0x1400..3 and
// 0x1800..3 sub 1, 2, 5, and the mapping objects 0x1600..3 / 0x1A00..3 sub 0
// then 1..n). An abort is a fact: recorded with its code, the scan goes on.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/codec.hpp"
#include "tissueq/firmware_if/drive.hpp"  // Outbox
#include "tissueq/firmware_if/sdo_upload.hpp"

namespace tissueq::hal_can {

namespace fi = tissueq::firmware_if;

struct ScanOptions {
  std::array<bool, 128> nodes{};           // [n]: probe node n (1..127); none set: 1..127
  std::uint32_t listen_us = 300000;        // listen for boot-ups / heartbeats first
  std::uint32_t probe_timeout_us = 50000;  // SDO probe of 0x1000 (a node that is absent)
  std::uint32_t sdo_timeout_us = 100000;   // each read of a found node
  std::uint8_t max_parallel = 8;           // nodes read at the same time (1..16)
  std::uint8_t give_up_after = 3;          // timeouts in a row: the node stopped answering
};

enum class ReadStatus : std::uint8_t { kNotRead, kOk, kAborted, kTimedOut, kProtocolError };
const char* to_string(ReadStatus s) noexcept;

struct ObjectRead {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  ReadStatus status = ReadStatus::kNotRead;
  std::uint8_t size = 0;         // bytes (expedited 1..4; segmented: min(total, 255))
  std::uint32_t value = 0;       // first 4 bytes, little-endian
  std::uint32_t abort_code = 0;  // kAborted / kTimedOut (0x05040000)
};

struct NodeReport {
  static constexpr std::size_t kMaxReads = 16 + 24 + 8 * 9;
  std::uint8_t node = 0;
  bool heard_bootup = false;     // a boot-up frame (0x700 + node, state 0)
  bool heard_heartbeat = false;  // a heartbeat with a state
  fi::NmtState last_state = fi::NmtState::kBootUp;
  std::uint32_t heartbeats = 0;
  std::uint32_t heartbeat_interval_us = 0;  // between the last two heartbeats (0: unknown)
  bool answered_sdo = false;                // answered any SDO (probe or read)
  bool gave_up = false;                     // stopped answering: later objects not read
  std::uint16_t last_emcy = 0;
  std::uint32_t emcies = 0;
  std::array<ObjectRead, kMaxReads> reads{};
  std::size_t read_count = 0;
  char device_name[fi::SdoUpload::kMaxBytes + 1] = {};  // 0x1008 when read, NUL-terminated
  bool device_name_truncated = false;

  // The read of (index, sub), or nullptr when it was not attempted.
  const ObjectRead* find(std::uint16_t index, std::uint8_t sub) const noexcept;
  // true and `value` when (index, sub) was read successfully.
  bool value(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) const noexcept;
};

class BusScanner {
 public:
  enum class Phase : std::uint8_t { kIdle, kListen, kProbe, kRead, kDone };

  // false (nothing changed) for max_parallel outside 1..16, zero timeouts or
  // node 0 selected. Resets every result.
  bool configure(const ScanOptions& opt) noexcept;
  void begin(std::uint64_t now_us) noexcept;
  // Every received frame, any phase: heartbeats / boot-ups, EMCYs, SDO answers.
  void on_frame(const fi::CanFrame& f, std::uint64_t now_us) noexcept;
  // One step (call every millisecond or so): the frames to send in `out`.
  Phase step(std::uint64_t now_us, fi::Outbox& out) noexcept;
  Phase phase() const noexcept { return phase_; }

  // Found nodes (heard or answering), in node order; i < found().
  std::size_t found() const noexcept;
  const NodeReport& report(std::size_t i) const noexcept;
  // The report of node n if found, else nullptr.
  const NodeReport* node(std::uint8_t n) const noexcept;
  // Nodes probed without any answer (absent), for the summary.
  std::size_t silent() const noexcept;
  const ScanOptions& options() const noexcept { return opt_; }

 private:
  struct NodeState {
    bool present = false;  // heard or answered
    bool probed = false, probing = false, done = false, reading = false;
    std::uint8_t timeouts_in_row = 0;
    std::uint16_t step = 0;  // position in the read plan
    std::uint8_t map_sub = 0, map_count = 0;
    std::uint16_t cur_index = 0;  // the transfer in flight
    std::uint8_t cur_sub = 0;
    std::uint64_t last_hb_us = 0;
    fi::SdoUpload sdo;
    bool pending = false;
    fi::CanFrame tx{};
    NodeReport report;
  };
  void record(NodeState& s) noexcept;
  bool next_object(NodeState& s, std::uint16_t& index, std::uint8_t& sub) noexcept;
  void step_probe(std::uint64_t now_us, fi::Outbox& out) noexcept;
  void step_read(std::uint64_t now_us, fi::Outbox& out) noexcept;
  bool start_next(NodeState& s, std::uint64_t now_us, fi::Outbox& out) noexcept;

  ScanOptions opt_{};
  Phase phase_ = Phase::kIdle;
  std::uint64_t listen_end_us_ = 0;
  std::array<NodeState, 128> nodes_{};  // [0] unused
};

const char* to_string(BusScanner::Phase p) noexcept;

}  // namespace tissueq::hal_can
