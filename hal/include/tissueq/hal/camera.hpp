#pragma once
// A camera delivering RGB frames into a caller-owned buffer. Not real-time:
// grab() may block for up to one frame period (or the backend's timeout). It
// runs in the vision thread, or inline in lockstep simulation.
#include <cstddef>
#include <cstdint>

#include "tissueq/rt/status.hpp"

namespace tissueq::hal {

// A caller-owned, tightly packed 8-bit RGB image (row 0 at the top).
struct FrameBuffer {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t capacity = 0;  // bytes available at data
  std::size_t bytes() const noexcept {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3U;
  }
};

struct FrameInfo {
  std::int64_t stamp_ns = 0;   // capture time (CLOCK_MONOTONIC or sim time)
  std::uint64_t sequence = 0;  // increments by one per delivered frame
};

class Camera {
 public:
  virtual ~Camera() = default;

  // The size of the frames this camera delivers; valid after a successful open.
  virtual int width() const noexcept = 0;
  virtual int height() const noexcept = 0;

  // Grabs the next frame into `buf` (its width/height are set by the call).
  // ok: a new frame is in buf, `info` describes it.
  // error(kInvalidArgument): buf.capacity < width*height*3; nothing written.
  // error(kTimeout|kIoError): no frame this time; may retry.
  // error(kEndOfStream): a file or image sequence has ended; retrying won't help.
  virtual rt::Status grab(FrameBuffer& buf, FrameInfo& info) noexcept = 0;
};

}  // namespace tissueq::hal
