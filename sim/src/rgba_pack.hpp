#pragma once
// RGBA rows (OSMesa's colour buffer) packed into RGB (hal::FrameBuffer).
#include <cstdint>

namespace tissueq::sim::detail {

// dst[3 i .. 3 i + 2] = src[4 i .. 4 i + 2] for i in [0, n); writes no byte of
// dst outside [0, 3 n). Real-time safe: yes.
void pack_rgba_row(const std::uint8_t* __restrict src, std::uint8_t* __restrict dst,
                   int n) noexcept;

}  // namespace tissueq::sim::detail
