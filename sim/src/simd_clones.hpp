#pragma once
// TISSUEQ_SIMD_CLONES before a function: an AVX2 and a baseline version of
// it, picked at load time (an ifunc). Not under ThreadSanitizer: its
// instrumented ifunc resolver runs before the runtime is up and crashes the
// program at load (seen with GCC 12), so a TSan build has the baseline
// versions only (the same results: the functions it marks are element-wise,
// no reassociation, no contraction).
#if defined(__SANITIZE_THREAD__)
#define TISSUEQ_SIMD_CLONES
#else
#define TISSUEQ_SIMD_CLONES [[gnu::target_clones("avx2", "default")]]
#endif
