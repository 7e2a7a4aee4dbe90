// SPDX-License-Identifier: MIT
// Value parsers of vorton-demo's flags and --compare keys. Every error names the flag and the value
// ("--theta 3: out of range [0, 2]"), so the same message serves `--theta 3` and `--compare tree-grid:theta=3`.
#pragma once

#include <string>

#include "vorton/vorton.h"

namespace vorton::demo {

/// InvalidArgument "FLAG VALUE: WHY".
Status Bad(const std::string& flag, const std::string& value, const std::string& why);

/// Strict conversions: the whole string, finite, in range; false otherwise.
bool ToFloat(const std::string& s, float* out);
bool ToLong(const std::string& s, long* out);

/// A finite number in [lo, hi] (or (lo, hi] when openLo).
Status ParseFloatIn(const std::string& flag, const std::string& v, float lo, float hi, bool openLo, float* out);
/// An integer in [lo, hi].
Status ParseIntIn(const std::string& flag, const std::string& v, long lo, long hi, long* out);
/// A number in (0, 100] or "off" (= 0).
Status ParseMollify(const std::string& flag, const std::string& v, float* out);
/// "X,Y,Z" of finite numbers.
Status ParseVec(const std::string& flag, const std::string& v, Vec3* out);
/// "WxH", each in [16, 8192].
Status ParseSize(const std::string& flag, const std::string& v, int* width, int* height);

/// A name of the library's enums (vorton/settings.h Parse overloads).
template <class E>
Status ParseEnum(const std::string& flag, const std::string& v, E* out) {
    if (!Parse(v, out)) return Bad(flag, v, "unknown name");
    return {};
}

}  // namespace vorton::demo
