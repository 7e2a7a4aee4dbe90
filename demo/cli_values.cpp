// SPDX-License-Identifier: MIT
#include "cli_values.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace vorton::demo {

Status Bad(const std::string& flag, const std::string& value, const std::string& why) {
    return Status::Invalid(flag + " " + value + ": " + why);
}

bool ToFloat(const std::string& s, float* out) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(s.c_str(), &end);
    if (*end != '\0' || errno == ERANGE || !std::isfinite(d)) return false;
    *out = float(d);
    return std::isfinite(*out);
}

bool ToLong(const std::string& s, long* out) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE) return false;
    *out = v;
    return true;
}

Status ParseFloatIn(const std::string& flag, const std::string& v, float lo, float hi, bool openLo, float* out) {
    float f;
    if (!ToFloat(v, &f)) return Bad(flag, v, "expected a finite number");
    if (f < lo || f > hi || (openLo && f == lo)) {
        char range[96];
        std::snprintf(range, sizeof range, "out of range %s%g, %g]", openLo ? "(" : "[", double(lo), double(hi));
        return Bad(flag, v, range);
    }
    *out = f;
    return {};
}

Status ParseIntIn(const std::string& flag, const std::string& v, long lo, long hi, long* out) {
    long i;
    if (!ToLong(v, &i)) return Bad(flag, v, "expected an integer");
    if (i < lo || i > hi) return Bad(flag, v, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    *out = i;
    return {};
}

Status ParseMollify(const std::string& flag, const std::string& v, float* out) {
    if (v == "off") {
        *out = 0.0f;
        return {};
    }
    return ParseFloatIn(flag, v, 0.0f, 100.0f, true, out);
}

Status ParseVec(const std::string& flag, const std::string& v, Vec3* out) {
    float c[3];
    std::size_t start = 0;
    for (int a = 0; a < 3; ++a) {
        const std::size_t comma = v.find(',', start);
        if ((a < 2) == (comma == std::string::npos)) return Bad(flag, v, "expected X,Y,Z");
        const std::string part = v.substr(start, a < 2 ? comma - start : std::string::npos);
        if (!ToFloat(part, &c[a])) return Bad(flag, v, "expected X,Y,Z of finite numbers");
        start = comma + 1;
    }
    *out = {c[0], c[1], c[2]};
    return {};
}

Status ParseSize(const std::string& flag, const std::string& v, int* width, int* height) {
    const std::size_t x = v.find('x');
    long w = 0, h = 0;
    if (x == std::string::npos || !ToLong(v.substr(0, x), &w) || !ToLong(v.substr(x + 1), &h))
        return Bad(flag, v, "expected WxH, e.g. 640x480");
    if (w < 16 || h < 16 || w > 8192 || h > 8192) return Bad(flag, v, "width and height must be in [16, 8192]");
    *width = int(w);
    *height = int(h);
    return {};
}

}  // namespace vorton::demo
