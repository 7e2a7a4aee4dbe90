// SPDX-License-Identifier: MIT
// GetBuildInfo (vorton/version.h). VORTON_VERSION_STRING and VORTON_BUILD_TYPE come from CMake.
#include "vorton/version.h"

#ifndef VORTON_VERSION_STRING
#define VORTON_VERSION_STRING "unknown"
#endif
#ifndef VORTON_BUILD_TYPE
#define VORTON_BUILD_TYPE "unknown"
#endif

namespace vorton {

namespace {

// The clone that target_clones("avx512f", "avx2", "default") resolves to: the resolver takes the
// highest-priority ISA the CPU (and the OS, for the register state) supports, as __builtin_cpu_supports
// reports it.
const char* KernelIsa() {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return "avx512f";
    if (__builtin_cpu_supports("avx2")) return "avx2";
    return "default";
#else
    return "default";
#endif
}

}  // namespace

BuildInfo GetBuildInfo() {
#if defined(__clang__)
    static const char* const kCompiler = "clang " __clang_version__;
#elif defined(__GNUC__)
    static const char* const kCompiler = "GCC " __VERSION__;
#else
    static const char* const kCompiler = "unknown compiler";
#endif
    return {VORTON_VERSION_STRING, kCompiler, VORTON_BUILD_TYPE, KernelIsa()};
}

}  // namespace vorton
