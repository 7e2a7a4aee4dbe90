// SPDX-License-Identifier: MIT
// Per-ISA clones of the vectorised kernels. On x86-64 (gcc and clang, ELF with ifunc) VORTON_SIMD_CLONES
// compiles the function three times, for AVX-512F, AVX2 and the baseline, and the loader picks the widest
// the CPU has; every clone performs the same IEEE operations in the same per-lane order (no FMA: the build
// uses -ffp-contract=off), so only the lane count differs. Elsewhere (ARM64, WebAssembly, 32-bit x86
// without the attribute's support) it expands to nothing: the auto-vectoriser emits NEON / SIMD128 for the
// baseline ISA with the same per-lane order. Define VORTON_NO_SIMD_CLONES to get the baseline alone on
// x86-64 too (a build that must match another one's code exactly, or a toolchain without ifunc).
//
// clang does not clone function templates: put the attribute on plain functions (wrap a template in one
// plain function per instantiation, as grid_sample.cpp does).
#pragma once

#if defined(__x86_64__) && defined(__ELF__) && !defined(VORTON_NO_SIMD_CLONES)
#define VORTON_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#define VORTON_SIMD_CLONES_NAME "avx512f/avx2/default"
#else
#define VORTON_SIMD_CLONES
#define VORTON_SIMD_CLONES_NAME "none (baseline ISA)"
#endif
