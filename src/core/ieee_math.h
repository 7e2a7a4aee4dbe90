// SPDX-License-Identifier: MIT
// Transcendental functions built from IEEE basic operations only (+ - * / sqrt, exact conversions and
// exponent-field bit manipulation), evaluated in a fixed order, so every platform computes the same bits
// (docs/determinism.md). libm's exp, log, cbrt, pow, sin and cos are not required to be correctly rounded:
// glibc picks FMA variants at run time on x86-64, ARM64 and x86-64 glibc builds differ, MSVC's CRT differs
// again, and a library update may change a last bit. Jolt's cross-platform determinism mode does the same.
//
// Every libm call that the step (and the particle generators) reach goes through one of these instead
// (docs/determinism.md lists them). Accuracy, measured against long double libm over the ranges used and
// beyond (tests/unit/test_ieee_math.cpp asserts 2 ulp): Exp 1.13 ulp, Log 0.84, Cbrt 0.95, Sin 1.56 and
// Cos 1.42 ulp (absolute 1.7e-16 on [0, 2 pi]); glibc's exp is 0.51 ulp. ScaledBesselI agrees with
// libstdc++'s exp(-t) cyl_bessel_i(n, t) to 1.4e-14 relative. Cost per call on x86-64 (glibc in
// brackets): Exp 8-12 ns (3.4), Log 9-14 (3.3), Cbrt 15-19 (9-13), SinCos 21-24 (13-19); a Poisson
// mollification kernel 0.16 us (libstdc++'s Bessel: 3.9 us).
// floor, ceil, round, trunc, fmod and sqrt are exact IEEE operations and stay as they are.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace vorton::detail {

constexpr double kIeeePi = 3.14159265358979323846;

inline std::uint64_t DoubleBits(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

inline double BitsDouble(std::uint64_t b) {
    double x;
    std::memcpy(&x, &b, sizeof x);
    return x;
}

// 2^k for k in [-1022, 1023], exact.
inline double Pow2(int k) {
    return BitsDouble(std::uint64_t(k + 1023) << 52);
}

// Round to nearest integer (ties away from zero) of |x| < 2^52, as a double: exact operations only.
inline double RoundToInt(double x) {
    return double(std::int64_t(x < 0.0 ? x - 0.5 : x + 0.5));
}

/// e^x. |x| is reduced to r = x - k ln2, |r| <= ln2/2 (Cody-Waite: ln2 in two parts, the first with 32
/// trailing zero bits so k * ln2Hi is exact), e^r by its Taylor series to r^13 (truncation < 3e-18), then
/// scaled by 2^k (exact). Overflow gives +inf, underflow 0 (results below 2^-1022 lose bits gradually).
inline double Exp(double x) {
    if (x != x) return x;
    if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
    if (x < -745.1332191019412) return 0.0;
    constexpr double kInvLn2 = 1.44269504088896338700;
    constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
    const double k = RoundToInt(x * kInvLn2);
    const double r = (x - k * kLn2Hi) - k * kLn2Lo;
    // Horner from the highest term: 1/n! rounded to double.
    double p = 1.6059043836821614599e-10;   // 1/13!
    p = 2.0876756987868098979e-09 + r * p;  // 1/12!
    p = 2.5052108385441718775e-08 + r * p;  // 1/11!
    p = 2.7557319223985890653e-07 + r * p;  // 1/10!
    p = 2.7557319223985892511e-06 + r * p;  // 1/9!
    p = 2.4801587301587301566e-05 + r * p;  // 1/8!
    p = 1.9841269841269841253e-04 + r * p;  // 1/7!
    p = 1.3888888888888889419e-03 + r * p;  // 1/6!
    p = 8.3333333333333332177e-03 + r * p;  // 1/5!
    p = 4.1666666666666664354e-02 + r * p;  // 1/4!
    p = 1.6666666666666665741e-01 + r * p;  // 1/3!
    p = 0.5 + r * p;
    p = 1.0 + r * p;
    p = 1.0 + r * p;
    const int ki = int(k);
    // Two factors keep 2^k representable at both ends of the range (k in [-1075, 1024]).
    return ki >= -1021 ? (ki <= 1023 ? p * Pow2(ki) : p * 2.0 * Pow2(ki - 1))
                       : p * Pow2(ki + 600) * Pow2(-600);
}

/// Natural logarithm, x > 0 (log 0 = -inf, negative or NaN: NaN, log inf = inf). x = 2^e (1 + f) with
/// 1 + f in [sqrt(1/2), sqrt(2)); log(1 + f) = f - (f^2/2 - s (f^2/2 + R(s^2))), s = f / (2 + f), R the
/// series of 2 atanh(s) - 2 s to s^24 (|s| < 0.172, truncation < 1e-19); e ln2 added in two parts.
inline double Log(double x) {
    if (!(x > 0.0))
        return x == 0.0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
    if (x == std::numeric_limits<double>::infinity()) return x;
    int e = 0;
    if (x < 2.2250738585072014e-308) {  // subnormal: scale into the normal range first (exact)
        x *= 18014398509481984.0;       // 2^54
        e = -54;
    }
    const std::uint64_t b = DoubleBits(x);
    e += int(b >> 52) - 1023;
    double m = BitsDouble((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // in [1, 2)
    if (m > 1.4142135623730951) {
        m *= 0.5;
        ++e;
    }
    const double f = m - 1.0, s = f / (2.0 + f), z = s * s;
    // 2/(2n+1), n = 1..12, rounded once at compile time (the same constants everywhere).
    constexpr double kC[12] = {2.0 / 3,  2.0 / 5,  2.0 / 7,  2.0 / 9,  2.0 / 11, 2.0 / 13,
                               2.0 / 15, 2.0 / 17, 2.0 / 19, 2.0 / 21, 2.0 / 23, 2.0 / 25};
    double r = kC[11];
    for (int n = 10; n >= 0; --n) r = kC[n] + z * r;
    r *= z;
    const double hfsq = 0.5 * f * f;
    constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
    const double de = double(e);
    return de * kLn2Hi - ((hfsq - (s * (hfsq + r) + de * kLn2Lo)) - f);
}

/// Cube root, any sign (cbrt(-x) = -cbrt(x), 0, inf and NaN returned as they are). |x| = 2^(3q) m with
/// m in [1, 8) (exponent bits; cbrt = 2^q cbrt(m) exactly), a first guess from m's bits (about 5 % off),
/// then three Halley steps y <- y (y^3 + 2x) / (2 y^3 + x) (cubic
/// convergence: 5e-2 -> 1e-4 -> 1e-12 -> rounding) and one Newton step that settles the last bit.
inline double Cbrt(double x) {
    if (x == 0.0 || x != x || x == std::numeric_limits<double>::infinity() ||
        x == -std::numeric_limits<double>::infinity())
        return x;
    const bool negative = x < 0.0;
    double a = negative ? -x : x;
    int e = 0;
    if (a < 2.2250738585072014e-308) {  // subnormal: scale into the normal range first (exact)
        a *= 18014398509481984.0;       // 2^54
        e = -54;
    }
    // a = 2^(3q) m, m in [1, 8), so the iteration neither overflows nor underflows; cbrt(a) = 2^q cbrt(m).
    const std::uint64_t b = DoubleBits(a);
    e += int(b >> 52) - 1023;
    const int rem = ((e % 3) + 3) % 3, q = (e - rem) / 3;
    const double m = BitsDouble((b & 0x000FFFFFFFFFFFFFull) | (std::uint64_t(1023 + rem) << 52));
    // First guess: exponent / 3 and mantissa / 3 of the bit pattern (the classic cube-root bit hack).
    double y = BitsDouble(DoubleBits(m) / 3 + 0x2A9F7893782DA1CEull);
    for (int i = 0; i < 3; ++i) {
        const double y3 = y * y * y;
        y = y * (y3 + 2.0 * m) / (2.0 * y3 + m);
    }
    y = y - (y * y * y - m) / (3.0 * y * y);
    y *= Pow2(q);
    return negative ? -y : y;
}

/// x^(1/n) for n = 1, 2, 3 (the dimension of a grid or a lattice): x, sqrt(x), Cbrt(x).
inline double RootN(double x, int n);

/// sin and cos of x. x = k pi/2 + r with pi/2 in three parts (k pi/2 exact in the first two for
/// |k| < 2^20, so the reduction is accurate for |x| < 1e6, which covers the emission angles in [0, 2 pi)
/// and the generators' phases), |r| <= pi/4, Taylor series of sin r to r^17 and cos r to r^18 (truncation
/// < 1e-19), then the quadrant of k. Larger |x| lose accuracy but stay deterministic; inf and NaN: NaN.
inline void SinCos(double x, double* sinOut, double* cosOut) {
    if (!(x - x == 0.0)) {  // inf or NaN
        *sinOut = *cosOut = std::numeric_limits<double>::quiet_NaN();
        return;
    }
    constexpr double kTwoOverPi = 6.36619772367581382433e-01;
    constexpr double kPio2A = 1.57079632673412561417e+00;  // first 33 bits of pi/2
    constexpr double kPio2B = 6.07710050630396597660e-11;  // next 33 bits
    constexpr double kPio2C = 2.02226624871116645580e-21;  // the next 33 bits (the rest: < 1e-31)
    // floor and fmod are exact IEEE operations (no int conversion: any finite x is defined).
    const double k = std::floor(x * kTwoOverPi + 0.5);
    const double r = ((x - k * kPio2A) - k * kPio2B) - k * kPio2C;
    const double z = r * r;
    // sin r = r (1 - z/3! + z^2/5! - ...), cos r = 1 - z/2! + z^2/4! - ...; coefficients (-1)^n / n!.
    double s = 2.8114572543455207632e-15;    // 1/17!
    s = -7.6471637318198164759e-13 + z * s;  // -1/15!
    s = 1.6059043836821614599e-10 + z * s;   // 1/13!
    s = -2.5052108385441718775e-08 + z * s;  // -1/11!
    s = 2.7557319223985890653e-06 + z * s;   // 1/9!
    s = -1.9841269841269841253e-04 + z * s;  // -1/7!
    s = 8.3333333333333332177e-03 + z * s;   // 1/5!
    s = -1.6666666666666665741e-01 + z * s;  // -1/3!
    s = r + r * (z * s);
    double c = -1.5619206968586225271e-16;   // -1/18!
    c = 4.7794773323873852974e-14 + z * c;   // 1/16!
    c = -1.1470745597729724714e-11 + z * c;  // -1/14!
    c = 2.0876756987868098979e-09 + z * c;   // 1/12!
    c = -2.7557319223985892511e-07 + z * c;  // -1/10!
    c = 2.4801587301587301566e-05 + z * c;   // 1/8!
    c = -1.3888888888888889419e-03 + z * c;  // -1/6!
    c = 4.1666666666666664354e-02 + z * c;   // 1/4!
    c = 1.0 - 0.5 * z + z * (z * c);
    const double k4 = std::fmod(k, 4.0);
    const int q = int(k4 < 0.0 ? k4 + 4.0 : k4);
    const double sv = q == 0 ? s : q == 1 ? c : q == 2 ? -s : -c;
    const double cv = q == 0 ? c : q == 1 ? -s : q == 2 ? -c : s;
    *sinOut = sv;
    *cosOut = cv;
}

inline double Sin(double x) {
    double s, c;
    SinCos(x, &s, &c);
    return s;
}

/// e^-t I_n(t), n = 0..nmax, into out[0..nmax] (modified Bessel functions of the first kind, scaled; the
/// discrete Gaussian kernel of variance t), for t > 0. Miller's backward recurrence
/// I_{n-1} = I_{n+1} + (2n / t) I_n from an index N well above nmax and sqrt(t), normalised with
/// e^t = I_0 + 2 sum_{n>=1} I_n: no exponential at all, and the kernel sums to one by construction.
/// For t in (1e-12, 1e4] (the caller switches to a sampled Gaussian above t = 600).
inline void ScaledBesselI(double t, int nmax, double* out) {
    // Start index: the tail beyond N is below exp(-(N - nmax)^2 / 2t) relative; 12 sqrt(t) + 32 puts it
    // under 1e-30 for every t here (and the recurrence forgets its start by then).
    int sq = 0;
    while (double(sq) * sq < t) ++sq;  // ceil(sqrt(t)) without libm, t <= 1e4
    const int n0 = nmax + 12 * sq + 32;
    double next = 0.0, cur = 1e-300, sum = 0.0;  // y_{n+1}, y_n, sum_{k>=n} y_k
    for (int n = n0; n >= 1; --n) {
        const double prev = next + (2.0 * n / t) * cur;  // y_{n-1}
        if (n <= nmax) out[n] = cur;
        sum += cur;
        next = cur;
        cur = prev;
        if (cur > 1e250) {  // rescale everything kept so far (exact powers of two would also do)
            constexpr double kDown = 1e-250;
            cur *= kDown;
            next *= kDown;
            sum *= kDown;
            for (int k = n; k <= nmax; ++k) out[k] *= kDown;
        }
    }
    out[0] = cur;
    const double total = cur + 2.0 * sum;
    for (int k = 0; k <= nmax; ++k) out[k] /= total;
}

inline double RootN(double x, int n) {
    // sqrt is an exact IEEE operation (correctly rounded everywhere).
    return n == 1 ? x : n == 2 ? std::sqrt(x) : Cbrt(x);
}

}  // namespace vorton::detail
