// SPDX-License-Identifier: MIT
// core/ieee_math.h: the transcendental functions the step uses instead of libm (cross-platform bits).
// Accuracy against long double libm (80-bit on x86-64, 128-bit on ARM64) over the ranges the library
// uses and beyond; special values; ScaledBesselI against libstdc++'s cyl_bessel_i.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/ieee_math.h"

using namespace vorton::detail;

namespace {

// Error of `got` in units in the last place of the double nearest to `ref`.
double UlpError(double got, long double ref) {
    const double r = double(ref);
    if (r == 0.0) return got == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    const double ulp = std::nextafter(std::fabs(r), std::numeric_limits<double>::infinity()) - std::fabs(r);
    return double(std::fabs((long double)got - ref) / ulp);
}

// Maximum ulp error of f against ref over n points spread evenly in [lo, hi] (a fixed grid: reproducible).
template <class F, class R>
double MaxUlp(F f, R ref, double lo, double hi, int n) {
    double worst = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double x = lo + (hi - lo) * (double(i) / n);
        worst = std::max(worst, UlpError(f(x), ref((long double)x)));
    }
    return worst;
}

// The same over a logarithmic sweep of [lo, hi], lo > 0.
template <class F, class R>
double MaxUlpLog(F f, R ref, double lo, double hi, int n) {
    double worst = 0.0;
    const double ratio = std::log(hi) - std::log(lo);  // not log(hi / lo): 1e300 / 1e-300 overflows
    for (int i = 0; i <= n; ++i) {
        const double x = lo * std::exp(ratio * (double(i) / n));
        worst = std::max(worst, UlpError(f(x), ref((long double)x)));
    }
    return worst;
}

// Bound: 2 ulp. The measured maxima (docs/determinism.md) are about 1 ulp: a polynomial evaluated in
// double rounds once per Horner step, so a last-bit error is expected; 2 ulp catches a wrong coefficient
// or reduction constant (those give 1e3+ ulp) while allowing the rounding of the reconstruction.
constexpr double kUlpBound = 2.0;

}  // namespace

TEST(IeeeMath, ExpWithinTwoUlp) {
    auto f = [](double x) { return Exp(x); };
    auto ref = [](long double x) { return std::exp(x); };
    // Combustion and PSE use [-50, 0]; the whole normal range is covered too.
    EXPECT_LE(MaxUlp(f, ref, -50.0, 1.0, 200000), kUlpBound);
    EXPECT_LE(MaxUlp(f, ref, -1e-6, 1e-6, 20000), kUlpBound);
    EXPECT_LE(MaxUlp(f, ref, -708.0, 709.0, 200000), kUlpBound);
    EXPECT_EQ(Exp(0.0), 1.0);
    EXPECT_EQ(Exp(-1e4), 0.0);
    EXPECT_EQ(Exp(1e4), std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isnan(Exp(std::numeric_limits<double>::quiet_NaN())));
    // Subnormal results: relative error grows as bits are lost; within 1 subnormal ulp (4.9e-324) of libm.
    EXPECT_NEAR(Exp(-740.0), std::exp(-740.0), 5e-324);
}

TEST(IeeeMath, LogWithinTwoUlp) {
    auto f = [](double x) { return Log(x); };
    auto ref = [](long double x) { return std::log(x); };
    EXPECT_LE(MaxUlp(f, ref, 0.5, 2.0, 200000), kUlpBound);  // near 1, where the result is small
    EXPECT_LE(MaxUlpLog(f, ref, 1e-300, 1e300, 200000), kUlpBound);
    EXPECT_LE(MaxUlpLog(f, ref, 4e-320, 1e-308, 2000), kUlpBound);  // subnormal arguments
    EXPECT_EQ(Log(1.0), 0.0);
    EXPECT_EQ(Log(0.0), -std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isnan(Log(-1.0)));
    EXPECT_EQ(Log(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
}

TEST(IeeeMath, CbrtWithinTwoUlp) {
    auto f = [](double x) { return Cbrt(x); };
    auto ref = [](long double x) { return std::cbrt(x); };
    EXPECT_LE(MaxUlpLog(f, ref, 1e-30, 1e30, 200000), kUlpBound);  // radii, volumes, cell measures
    EXPECT_LE(MaxUlpLog(f, ref, 1e-307, 1e307, 100000), kUlpBound);
    EXPECT_LE(MaxUlpLog(f, ref, 5e-324, 1e-308, 2000), kUlpBound);
    EXPECT_EQ(Cbrt(27.0), 3.0);  // exact cubes come out exact (the final Newton step)
    EXPECT_EQ(Cbrt(-8.0), -2.0);
    EXPECT_EQ(Cbrt(0.0), 0.0);
    EXPECT_EQ(Cbrt(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
}

TEST(IeeeMath, SinCosWithinTwoUlp) {
    auto s = [](double x) {
        double a, b;
        SinCos(x, &a, &b);
        return a;
    };
    auto c = [](double x) {
        double a, b;
        SinCos(x, &a, &b);
        return b;
    };
    auto sref = [](long double x) { return std::sin(x); };
    auto cref = [](long double x) { return std::cos(x); };
    // Emission angles: [0, 2 pi). Near the zeros of sin and cos the ulp of the result shrinks while the
    // reduction's absolute error does not, so the sweep avoids the 1e-3 neighbourhoods of k pi/2 and an
    // absolute bound covers them (below).
    double worst = 0.0;
    for (int i = 0; i <= 200000; ++i) {
        const double x = 2.0 * kIeeePi * (double(i) / 200000);
        const double frac = std::fmod(x / (0.5 * kIeeePi) + 0.5, 1.0) - 0.5;
        if (std::fabs(frac) < 1e-3) continue;
        worst = std::max({worst, UlpError(s(x), sref(x)), UlpError(c(x), cref(x))});
    }
    EXPECT_LE(worst, kUlpBound);
    double absWorst = 0.0;
    for (int i = 0; i <= 200000; ++i) {
        const double x = -1000.0 + 2000.0 * (double(i) / 200000);
        absWorst = std::max({absWorst, double(std::fabs(s(x) - sref(x))), double(std::fabs(c(x) - cref(x)))});
    }
    // Absolute: 2 ulp of 1 (4.4e-16); the reduction's error k * 1e-31 is far below.
    EXPECT_LE(absWorst, 4.5e-16);
    EXPECT_EQ(s(0.0), 0.0);
    EXPECT_EQ(c(0.0), 1.0);
}

TEST(IeeeMath, RootN) {
    EXPECT_EQ(RootN(5.0, 1), 5.0);
    EXPECT_EQ(RootN(16.0, 2), 4.0);
    EXPECT_EQ(RootN(64.0, 3), 4.0);
}

TEST(IeeeMath, ScaledBesselMatchesLibstdcxxAndSumsToOne) {
    // Poisson mollification: t in (1e-12, 600], taps up to ceil(3 sqrt(t)). Reference: libstdc++'s
    // exp(-t) I_n(t) (itself accurate to ~1e-15 relative where it does not overflow). Bound 1e-12 relative
    // for taps above 1e-30 of the centre tap (smaller ones are beyond the kernel's precision anyway):
    // measured max 2e-14 (docs/determinism.md), so 1e-12 leaves margin while a wrong recurrence start
    // (too few terms) gives 1e-3 and more.
    for (double t : {1e-11, 1e-6, 0.01, 0.3, 1.0, 2.5, 10.0, 47.0, 150.0, 599.0}) {
        int half = std::max(1, int(std::ceil(3.0 * std::sqrt(t))));
        std::vector<double> w(std::size_t(half) + 1);
        ScaledBesselI(t, half, w.data());
        double sum = w[0];
        for (int n = 1; n <= half; ++n) sum += 2.0 * w[std::size_t(n)];
        // The taps within 3 sqrt(t) hold all but the Gaussian tail beyond 3 sigma (0.27 %).
        EXPECT_GT(sum, 0.997) << "t=" << t;
        EXPECT_LE(sum, 1.0 + 1e-14) << "t=" << t;
        for (int n = 0; n <= half; ++n) {
            const double ref = std::exp(-t) * std::cyl_bessel_i(double(n), t);
            if (ref < 1e-30 * w[0]) continue;
            EXPECT_NEAR(w[std::size_t(n)] / ref, 1.0, 1e-12) << "t=" << t << " n=" << n;
        }
    }
}
