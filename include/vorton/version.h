// SPDX-License-Identifier: MIT
// Build information of the library: what `vorton-demo --version` prints and a bug report should quote.
#pragma once

namespace vorton {

struct BuildInfo {
    const char* version;    ///< Library version "major.minor.patch" (the CMake project version).
    const char* compiler;   ///< Compiler that built the library, e.g. "GCC 12.2.0".
    const char* buildType;  ///< CMake build type, e.g. "Release" ("unknown" outside CMake).
    /// Instruction set the vectorised kernels (target_clones) dispatch to on this CPU: "avx512f", "avx2"
    /// or "default". Bits do not depend on it (docs/determinism.md); speed does.
    const char* kernelIsa;
};

/// The build information of the linked library (static strings).
BuildInfo GetBuildInfo();

}  // namespace vorton
