// RGBA -> RGB rows (rgba_pack.hpp).
#include "rgba_pack.hpp"

#include <cstring>

#include "simd_clones.hpp"

namespace tissueq::sim::detail {

// One row of n pixels, RGBA -> RGB. Four pixels a step through a byte
// shuffle (pshufb in the AVX2 version): its 16-byte store writes 4 bytes past
// the 12 it means, which the next steps overwrite, so it stops 2 pixels
// short of the row's end; the rest four bytes a pixel, the next pixel's copy
// overwriting the fourth, and the last pixel its three (the byte after it
// belongs to the next row or lies past the buffer).
using Bytes16 = std::uint8_t __attribute__((vector_size(16)));
TISSUEQ_SIMD_CLONES void pack_rgba_row(const std::uint8_t* __restrict src,
                                       std::uint8_t* __restrict dst, int n) noexcept {
#if !defined(__clang__)
  const Bytes16 pick = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 15, 15, 15};
#endif
  int i = 0;
  for (; i + 6 <= n; i += 4) {
    Bytes16 v;
    std::memcpy(&v, src + 4 * i, sizeof v);
#if defined(__clang__)
    v = __builtin_shufflevector(v, v, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 15, 15, 15);
#else
    v = __builtin_shuffle(v, pick);
#endif
    std::memcpy(dst + 3 * i, &v, sizeof v);
  }
  for (; i < n - 1; ++i) std::memcpy(dst + 3 * i, src + 4 * i, 4);
  if (i < n) std::memcpy(dst + 3 * i, src + 4 * i, 3);
}

}  // namespace tissueq::sim::detail
