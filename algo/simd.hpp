#pragma once
// TASKREC_SIMD_CLONES: compile a hot kernel for AVX-512 and AVX2 as well as for the baseline x86-64 the
// project targets, and pick the best at load time (GCC's target_clones, resolved once by the dynamic
// loader; nothing per call). Each clone runs the same C++ loops, vectorised wider: the filter's sums are
// over tasks, lane by lane, so the result does not depend on the clone beyond the rounding of a fused
// multiply-add. Elsewhere (another compiler or architecture) it expands to nothing.
//
// Why: the sparse filter step's gather of listed transitions is bound by the number of instructions
// with baseline SSE2 (two doubles per instruction and a conversion from float per pair); measured on
// |T| = 64, |S| = 2048 the gather alone takes about 460 us baseline, 325 us with AVX2, 280 us with AVX-512.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define TASKREC_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define TASKREC_SIMD_CLONES
#endif
