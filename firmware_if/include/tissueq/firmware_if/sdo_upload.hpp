#pragma once
// SDO upload (read) client for objects of any length: expedited (1..4 bytes,
// as SdoClient) and segmented (CiA 301 7.2.4.3.4..7: initiate response with
// e = 0, then upload segment requests 0x60 / 0x70 with alternating toggle,
// each answered by up to 7 bytes, the last one with c = 1). For strings such
// as 0x1008 device name. The first kMaxBytes bytes are kept; a longer object
// is read to its end (up to kMaxTotal bytes, then aborted 0x05040005) and
// reported truncated.
//
// Pure: frames in through on_frame(), out as arguments; time as `now_us`.
// No allocation, no blocking, every call bounded: real-time safe.
#include <array>
#include <cstddef>
#include <cstdint>

#include "tissueq/firmware_if/frame.hpp"

namespace tissueq::firmware_if {

class SdoUpload {
 public:
  static constexpr std::size_t kMaxBytes = 64;               // kept
  static constexpr std::size_t kMaxTotal = 4096;             // read before giving up
  static constexpr std::uint32_t kOutOfMemory = 0x05040005;  // CiA 301 abort: out of memory

  enum class State : std::uint8_t {
    kIdle,
    kBusy,           // waiting for the server
    kDone,           // data() / size() hold the object (truncated() if longer than kMaxBytes)
    kAborted,        // the server aborted (abort_code()), or we did (toggle, too long)
    kTimedOut,       // no answer within the timeout; abort 0x05040000 produced
    kProtocolError,  // an answer that fits no step (other index, bad command)
  };

  SdoUpload() noexcept = default;
  explicit SdoUpload(std::uint32_t timeout_us) noexcept : timeout_us_(timeout_us) {}
  void set_timeout(std::uint32_t timeout_us) noexcept { timeout_us_ = timeout_us; }

  // Starts a read of (index, sub) from `node`. kOk: `out` is the initiate
  // request, state kBusy. kBadValue: busy or node outside 1..127.
  Result start(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint64_t now_us,
               CanFrame& out) noexcept;
  // Feeds a received frame (others than this node's SDO response are
  // ignored). When `send` comes back true, `out` must go on the bus: the next
  // segment request, or our abort (toggle error, object too long).
  State on_frame(const CanFrame& f, std::uint64_t now_us, CanFrame& out, bool& send) noexcept;
  // Timeout check: on expiry state kTimedOut, `out` = abort 0x05040000, send true.
  State on_tick(std::uint64_t now_us, CanFrame& out, bool& send) noexcept;

  State state() const noexcept { return state_; }
  void reset() noexcept { state_ = State::kIdle; }
  const std::uint8_t* data() const noexcept { return data_.data(); }
  std::size_t size() const noexcept { return kept_; }    // bytes kept (<= kMaxBytes)
  std::size_t total() const noexcept { return total_; }  // bytes the server sent
  bool truncated() const noexcept { return total_ > kept_; }
  bool segmented() const noexcept { return segmented_; }
  // The size a segmented initiate response indicated (0: not indicated or expedited).
  std::uint32_t indicated_size() const noexcept { return indicated_; }
  // The first 4 bytes as a little-endian number (an expedited value).
  std::uint32_t value() const noexcept;
  std::uint32_t abort_code() const noexcept { return abort_; }

 private:
  void keep(const std::uint8_t* p, std::size_t n) noexcept;
  void abort(std::uint32_t code, CanFrame& out, bool& send) noexcept;
  void request_segment(CanFrame& out, std::uint64_t now_us) noexcept;
  State on_initiate(const CanFrame& f, std::uint64_t now_us, CanFrame& out, bool& send) noexcept;
  State on_segment(const CanFrame& f, std::uint64_t now_us, CanFrame& out, bool& send) noexcept;

  std::uint32_t timeout_us_ = 100000;
  State state_ = State::kIdle;
  std::uint8_t node_ = 0;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool segmented_ = false;
  std::uint8_t toggle_ = 0;
  std::uint64_t deadline_us_ = 0;
  std::uint32_t indicated_ = 0;  // size indicated in the initiate response (0: none)
  std::array<std::uint8_t, kMaxBytes> data_{};
  std::size_t kept_ = 0;
  std::size_t total_ = 0;
  std::uint32_t abort_ = 0;
};

}  // namespace tissueq::firmware_if
