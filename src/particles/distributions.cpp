// SPDX-License-Identifier: MIT
// Initial distributions. Vortons sit on a cubic lattice of spacing hs with radius r = hs (3/4pi)^(1/3),
// so that each vorton's volume V = 4/3 pi r^3 equals its lattice cell hs^3 and Sum omega V approximates the
// vorticity integral.
#include "vorton/distributions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/ieee_math.h"
#include "core/rng.h"

namespace vorton {

namespace {

using detail::Cbrt;  // libm-free (core/ieee_math.h): the same initial state on every platform
using detail::Exp;
using detail::RootN;
using detail::Sin;
using detail::SinCos;

constexpr double kPi = 3.14159265358979323846;
const float kRadiusPerSpacing = float(Cbrt(3.0 / (4.0 * kPi)));

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

Status Bad(const char* field, double v, const char* expect) {
    return Status::Invalid(std::string(field) + " = " + Num(v) + ": " + expect);
}

bool FiniteVec(Vec3 v) { return IsFinite(v); }

// The lattice generators visit every cell of a box around the shape, with the spacing hs that gives the
// shape's volume / count per vorton. A shape far thinner or longer than hs would visit ~1e10 cells (minutes:
// a ring with core_radius = 1e-5 radius), or put all its points in no cell at all (an empty ring, which
// then ran without a word) or far too many (a tube much shorter than its core): refused with the fields
// named. The cell count is taken in double before any int conversion; 1e8 cells is about a second of loop.
constexpr double kMaxLatticeCells = 1e8;

Status LatticeTooLarge(const std::string& shape, double cells) {
    return Status::Invalid(shape + ": too thin or too long for its vorton spacing (the generating lattice would have " +
                           Num(cells) + " cells, limit 1e8); make the shape less extreme");
}

// made vortons against the count asked: none, or more than 8x, means the lattice does not resolve the shape.
Status CheckMade(const std::string& shape, std::size_t made, int count, double hs) {
    if (made > 0 && made <= 8 * std::size_t(count) + 64) return {};
    return Status::Invalid(shape + ": the lattice of spacing " + Num(hs) + " m (volume / count) gives " +
                           std::to_string(made) + " vortons for count " + std::to_string(count) +
                           ": the shape is too thin or too short for that spacing; change count or the shape");
}

// Orthonormal frame (e1, e2, axis).
void Frame(Vec3 axis, Vec3* e1, Vec3* e2) {
    const Vec3 helper = std::fabs(axis.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    *e1 = Cross(helper, axis);
    *e1 = *e1 / Length(*e1);
    *e2 = Cross(axis, *e1);
}

// The width the strengths of a Gaussian core delta are sampled with so that the field, each vorton spread
// over a ball of radius rho (variance rho^2 / 5 per axis, (2/5) rho^2 in a cross-section), has core delta:
// delta_s^2 = delta^2 - (2/5) rho^2, but at least delta / 2 and 1.5 lattice spacings hs, never more than delta
// (a kernel that wide leaves the core thicker than delta). The spacing floor is measured: the long-run
// preset's ring at 1500 vortons (the soak label's count) sampled on 1.04 hs turned disordered within 100 s
// (energy 2.6 E0), on 1.25 hs 1.18 E0, on 1.5 hs it stays within 1.1 E0; the scene's 4000 vortons are
// accounted in full (0.17 m > 1.5 hs = 0.16 m).
double SampledCore(bool account, double delta, double kernelCore, double vortonRadius, double hs) {
    if (!account) return delta;
    const double rho = std::max(kernelCore, vortonRadius);
    const double floor = std::max(0.5 * delta, 1.5 * hs);
    return std::min(delta, std::sqrt(std::max(delta * delta - 0.4 * rho * rho, floor * floor)));
}

}  // namespace

Status MakeRing(const RingDesc& d, float ambientTemperature, std::vector<VortonDesc>* out) {
    if (!FiniteVec(d.center)) return Status::Invalid("ring.center is not finite");
    if (!FiniteVec(d.axis) || Length(d.axis) <= 0) return Status::Invalid("ring.axis must be finite and non-zero");
    if (!(std::isfinite(d.radius) && d.radius > 0)) return Bad("ring.radius", d.radius, "must be finite and > 0");
    if (!(std::isfinite(d.coreRadius) && d.coreRadius > 0 && d.coreRadius < d.radius))
        return Bad("ring.core_radius", d.coreRadius, "must be finite, > 0 and < radius");
    if (!std::isfinite(d.circulation)) return Bad("ring.circulation", d.circulation, "must be finite");
    if (!(d.count > 0 && d.count <= 50000000)) return Bad("ring.count", d.count, "must be in [1, 5e7]");
    if (!(std::isfinite(d.kernelCore) && d.kernelCore >= 0)) return Bad("ring.kernel_core", d.kernelCore, "must be finite and >= 0");
    const Vec3 axis = d.axis / Length(d.axis);
    Vec3 e1, e2;
    Frame(axis, &e1, &e2);
    const bool gauss = d.profile == RingProfile::Gaussian;
    // Gaussian tubes are cut at 2.5 delta (exp(-6.25) = 0.2 % of the peak), uniform ones at delta.
    const double cut = gauss ? 2.5 * d.coreRadius : d.coreRadius;
    const double R = d.radius;
    const double tube = 2.0 * kPi * R * kPi * cut * cut;
    const double hs = Cbrt(tube / d.count);
    const std::string shape = "ring.core_radius = " + Num(d.coreRadius) + " (ring.radius = " + Num(d.radius) +
                              ", ring.count = " + std::to_string(d.count) + ")";
    const double nrD = std::ceil((R + cut) / hs), nzD = std::ceil(cut / hs);
    if (4.0 * nrD * nrD * 2.0 * nzD > kMaxLatticeCells) return LatticeTooLarge(shape, 4.0 * nrD * nrD * 2.0 * nzD);
    const int nr = int(nrD), nz = int(nzD);
    const double sampled = SampledCore(d.accountCore, d.coreRadius, d.kernelCore, hs * kRadiusPerSpacing, hs);
    struct P {
        double x, y, z, f, rho;
    };
    std::vector<P> pts;
    for (int k = -nz; k < nz; ++k)
        for (int j = -nr; j < nr; ++j)
            for (int i = -nr; i < nr; ++i) {
                const double x = (i + 0.5) * hs, y = (j + 0.5) * hs, z = (k + 0.5) * hs;
                const double rho = std::sqrt(x * x + y * y);
                const double dist2 = (rho - R) * (rho - R) + z * z;
                if (dist2 >= cut * cut || rho <= 0) continue;
                const double f = gauss ? Exp(-dist2 / (sampled * sampled)) : 1.0;
                pts.push_back({x, y, z, f, rho});
            }
    if (Status st = CheckMade(shape, pts.size(), d.count, hs); !st.ok()) return st;
    // Normalise so the discrete circulation Sum omega V / (2 pi rho) equals Gamma exactly.
    double gammaUnit = 0;
    for (const P& p : pts) gammaUnit += p.f * hs * hs * hs / (2.0 * kPi * p.rho);
    const double w0 = gammaUnit > 0 ? d.circulation / gammaUnit : 0.0;
    const float r = float(hs) * kRadiusPerSpacing;
    for (const P& p : pts) {
        VortonDesc v;
        const Vec3 local{float(p.x), float(p.y), float(p.z)};
        v.position = d.center + e1 * local.x + e2 * local.y + axis * local.z;
        const Vec3 tangent = (e2 * float(p.x) - e1 * float(p.y)) / float(p.rho);
        v.vorticity = tangent * float(w0 * p.f);
        v.radius = r;
        v.temperature = ambientTemperature;
        out->push_back(v);
    }
    return {};
}

Status MakeGaussianBlob(const GaussianBlobDesc& d, float ambientTemperature, std::vector<VortonDesc>* out) {
    if (!FiniteVec(d.center)) return Status::Invalid("gaussian-blob.center is not finite");
    if (!FiniteVec(d.vorticity)) return Status::Invalid("gaussian-blob.vorticity is not finite");
    if (!(std::isfinite(d.radius) && d.radius > 0)) return Bad("gaussian-blob.radius", d.radius, "must be finite and > 0");
    if (!std::isfinite(d.temperatureExcess)) return Bad("gaussian-blob.temperature", d.temperatureExcess, "must be finite");
    if (!(std::isfinite(d.densityExcess) && d.densityExcess > -1.0f))
        return Bad("gaussian-blob.density", d.densityExcess, "relative excess must be finite and > -1");
    if (d.densityExcess != 0.0f && d.temperatureExcess != 0.0f)
        return Status::Invalid("gaussian-blob: give temperature or density, not both");
    if (!(d.count > 0 && d.count <= 50000000)) return Bad("gaussian-blob.count", d.count, "must be in [1, 5e7]");
    const double cut = 3.0 * d.radius;
    const double hs = Cbrt(4.0 / 3.0 * kPi * cut * cut * cut / d.count);
    const int n = int(std::ceil(cut / hs));
    const float r = float(hs) * kRadiusPerSpacing;
    for (int k = -n; k < n; ++k)
        for (int j = -n; j < n; ++j)
            for (int i = -n; i < n; ++i) {
                const double x = (i + 0.5) * hs, y = (j + 0.5) * hs, z = (k + 0.5) * hs;
                const double d2 = x * x + y * y + z * z;
                if (d2 >= cut * cut) continue;
                const float f = float(Exp(-d2 / (double(d.radius) * d.radius)));
                VortonDesc v;
                v.position = d.center + Vec3{float(x), float(y), float(z)};
                v.vorticity = d.vorticity * f;
                v.radius = r;
                // rho = rho0 T0 / T (SPEC §6): a density excess rho'/rho0 = e f means T = T0 / (1 + e f).
                v.temperature = d.densityExcess != 0.0f ? ambientTemperature / (1.0f + d.densityExcess * f)
                                                        : ambientTemperature + d.temperatureExcess * f;
                out->push_back(v);
            }
    return {};
}

Status MakeNoiseBox(const NoiseBoxDesc& d, std::vector<VortonDesc>* out) {
    if (!FiniteVec(d.min) || !FiniteVec(d.max)) return Status::Invalid("noise-box.min/max are not finite");
    for (int a = 0; a < 3; ++a)
        if (!(d.max[a] >= d.min[a])) return Bad("noise-box.max", d.max[a], "must be >= min on every axis");
    if (!(d.count > 0 && d.count <= 50000000)) return Bad("noise-box.count", d.count, "must be in [1, 5e7]");
    if (!(std::isfinite(d.temperature) && d.temperature >= 0))
        return Bad("noise-box.temperature", d.temperature, "must be finite and >= 0 K (0 = ambient)");
    if (!(std::isfinite(d.magnitude) && d.magnitude >= 0)) return Bad("noise-box.magnitude", d.magnitude, "must be finite and >= 0");
    const Vec3 ext = d.max - d.min;
    double vol = 1;
    int active = 0;
    for (int a = 0; a < 3; ++a)
        if (ext[a] > 0) {
            vol *= ext[a];
            ++active;
        }
    const double hs = active ? RootN(vol / d.count, active) : 1.0;
    const float r = float(hs) * kRadiusPerSpacing;
    for (int i = 0; i < d.count; ++i) {
        using detail::Uniform01;
        using detail::UniformSigned;
        VortonDesc v;
        v.position = {d.min.x + ext.x * Uniform01(d.seed, 0, i, 0), d.min.y + ext.y * Uniform01(d.seed, 0, i, 1),
                      d.min.z + ext.z * Uniform01(d.seed, 0, i, 2)};
        v.vorticity = Vec3{UniformSigned(d.seed, 0, i, 3), UniformSigned(d.seed, 0, i, 4), UniformSigned(d.seed, 0, i, 5)} *
                      d.magnitude;
        v.radius = r;
        v.temperature = d.temperature;  // 0 = ambient (AddVortons)
        out->push_back(v);
    }
    return {};
}

Status MakeSheet(const SheetDesc& d, float ambientTemperature, std::vector<VortonDesc>* out) {
    if (!FiniteVec(d.center)) return Status::Invalid("sheet.center is not finite");
    if (!FiniteVec(d.normal) || Length(d.normal) <= 0) return Status::Invalid("sheet.normal must be finite and non-zero");
    if (!FiniteVec(d.velocityJump)) return Status::Invalid("sheet.velocity_jump is not finite");
    const Vec3 n = d.normal / Length(d.normal);
    const Vec3 jump = d.velocityJump - n * Dot(d.velocityJump, n);  // tangential part
    const float dU = Length(jump);
    if (!(dU > 0)) return Status::Invalid("sheet.velocity_jump must have a non-zero component along the sheet");
    if (!(std::isfinite(d.length) && d.length > 0)) return Bad("sheet.length", d.length, "must be finite and > 0");
    if (!(std::isfinite(d.width) && d.width > 0)) return Bad("sheet.width", d.width, "must be finite and > 0");
    if (!(std::isfinite(d.thickness) && d.thickness > 0)) return Bad("sheet.thickness", d.thickness, "must be finite and > 0");
    if (!(std::isfinite(d.perturbation) && d.perturbation >= 0))
        return Bad("sheet.perturbation", d.perturbation, "must be finite and >= 0");
    if (!(std::isfinite(d.wavelength) && d.wavelength > 0)) return Bad("sheet.wavelength", d.wavelength, "must be finite and > 0");
    if (!(d.count > 0 && d.count <= 50000000)) return Bad("sheet.count", d.count, "must be in [1, 5e7]");
    const Vec3 eu = jump / dU, ew = Cross(n, eu);
    // Lattice: layers across the thickness first (at least one), then a square in-plane spacing.
    const double hs = Cbrt(double(d.length) * d.width * d.thickness / d.count);
    const double ntD = std::max(1.0, std::round(d.thickness / hs));
    const double h2 = std::sqrt(double(d.length) * d.width * ntD / d.count);
    const double nuD = std::max(1.0, std::round(d.length / h2)), nwD = std::max(1.0, std::round(d.width / h2));
    if (!(ntD * nuD * nwD <= kMaxLatticeCells))
        return LatticeTooLarge("sheet.length = " + Num(d.length) + ", sheet.width = " + Num(d.width) +
                                   ", sheet.thickness = " + Num(d.thickness) + " (sheet.count = " + std::to_string(d.count) + ")",
                               ntD * nuD * nwD);
    const int nt = int(ntD), nu = int(nuD), nw = int(nwD);
    const double hu = double(d.length) / nu, hw = double(d.width) / nw, hn = double(d.thickness) / nt;
    const float r = float(Cbrt(3.0 * hu * hw * hn / (4.0 * kPi)));  // V = cell volume
    // omega = n x dU / t: Sum omega V = n x dU * length * width (the sheet strength times its area).
    const Vec3 omega = ew * float(dU / d.thickness);
    for (int k = 0; k < nt; ++k)
        for (int j = 0; j < nw; ++j)
            for (int i = 0; i < nu; ++i) {
                const double u = (i + 0.5) * hu - 0.5 * d.length, w = (j + 0.5) * hw - 0.5 * d.width;
                const double h = (k + 0.5) * hn - 0.5 * d.thickness + d.perturbation * Sin(2.0 * kPi * u / d.wavelength);
                VortonDesc v;
                v.position = d.center + eu * float(u) + ew * float(w) + n * float(h);
                v.vorticity = omega;
                v.radius = r;
                v.temperature = ambientTemperature;
                out->push_back(v);
            }
    return {};
}

Status MakeTube(const TubeDesc& d, float ambientTemperature, std::vector<VortonDesc>* out) {
    if (!FiniteVec(d.center)) return Status::Invalid("tube.center is not finite");
    if (!FiniteVec(d.axis) || Length(d.axis) <= 0) return Status::Invalid("tube.axis must be finite and non-zero");
    if (!(std::isfinite(d.coreRadius) && d.coreRadius > 0)) return Bad("tube.core_radius", d.coreRadius, "must be finite and > 0");
    if (!(std::isfinite(d.length) && d.length > 0)) return Bad("tube.length", d.length, "must be finite and > 0");
    if (!std::isfinite(d.circulation)) return Bad("tube.circulation", d.circulation, "must be finite");
    if (!(std::isfinite(d.perturbation) && d.perturbation >= 0))
        return Bad("tube.perturbation", d.perturbation, "must be finite and >= 0");
    if (!(std::isfinite(d.wavelength) && d.wavelength > 0)) return Bad("tube.wavelength", d.wavelength, "must be finite and > 0");
    if (!(d.count > 0 && d.count <= 50000000)) return Bad("tube.count", d.count, "must be in [1, 5e7]");
    if (!(std::isfinite(d.kernelCore) && d.kernelCore >= 0)) return Bad("tube.kernel_core", d.kernelCore, "must be finite and >= 0");
    const Vec3 axis = d.axis / Length(d.axis);
    Vec3 e1, e2;
    Frame(axis, &e1, &e2);
    const bool gauss = d.profile == RingProfile::Gaussian;
    const double cut = gauss ? 2.5 * d.coreRadius : d.coreRadius;  // as for rings
    const double hs = Cbrt(kPi * cut * cut * d.length / d.count);
    const std::string shape = "tube.core_radius = " + Num(d.coreRadius) + " (tube.length = " + Num(d.length) +
                              ", tube.count = " + std::to_string(d.count) + ")";
    const double nsD = std::max(1.0, std::round(d.length / hs)), ncD = std::ceil(cut / hs);
    if (!(nsD * 4.0 * ncD * ncD <= kMaxLatticeCells)) return LatticeTooLarge(shape, nsD * 4.0 * ncD * ncD);
    const int ns = int(nsD);
    const double ha = double(d.length) / ns;
    const int nc = int(ncD);
    const double sampled = SampledCore(d.accountCore, d.coreRadius, d.kernelCore, Cbrt(3.0 * hs * hs * ha / (4.0 * kPi)), hs);
    // One cross-section (in-plane lattice), normalised so that Sum omega hs^2 = Gamma exactly.
    struct P {
        double x, y, f;
    };
    std::vector<P> section;
    double unit = 0;
    for (int j = -nc; j < nc; ++j)
        for (int i = -nc; i < nc; ++i) {
            const double x = (i + 0.5) * hs, y = (j + 0.5) * hs, d2 = x * x + y * y;
            if (d2 >= cut * cut) continue;
            const double f = gauss ? Exp(-d2 / (sampled * sampled)) : 1.0;
            section.push_back({x, y, f});
            unit += f * hs * hs;
        }
    if (Status st = CheckMade(shape, section.size() * std::size_t(ns), d.count, hs); !st.ok()) return st;
    const double w0 = unit > 0 ? d.circulation / unit : 0.0;
    const float r = float(Cbrt(3.0 * hs * hs * ha / (4.0 * kPi)));
    const double k = 2.0 * kPi / d.wavelength;
    for (int s = 0; s < ns; ++s) {
        const double a = (s + 0.5) * ha - 0.5 * d.length;
        // Centre line c(a) = a axis + perturbation sin(k a) e1; vorticity along its tangent.
        double sinKa, cosKa;
        SinCos(k * a, &sinKa, &cosKa);
        const double off = d.perturbation * sinKa, slope = d.perturbation * k * cosKa;
        Vec3 t = axis + e1 * float(slope);
        t = t / Length(t);
        for (const P& p : section) {
            VortonDesc v;
            v.position = d.center + axis * float(a) + e1 * float(p.x + off) + e2 * float(p.y);
            v.vorticity = t * float(w0 * p.f);
            v.radius = r;
            v.temperature = ambientTemperature;
            out->push_back(v);
        }
    }
    return {};
}

Status MakeTracerBox(Vec3 mn, Vec3 mx, int count, std::vector<Vec3>* out) {
    if (!FiniteVec(mn) || !FiniteVec(mx)) return Status::Invalid("box.min/max are not finite");
    for (int a = 0; a < 3; ++a)
        if (!(mx[a] >= mn[a])) return Bad("box.max", mx[a], "must be >= min on every axis");
    if (!(count >= 0 && count <= 100000000)) return Bad("box.count", count, "must be in [0, 1e8]");
    if (count == 0) return {};
    const Vec3 ext = mx - mn;
    // Lattice spacing hs = (volume / count)^(1/k) over the k axes that hold at least one spacing; an axis
    // thinner than that gets one layer and leaves the spacing to the others, so the lattice has about
    // `count` points whatever the aspect ratio. (Dividing by a spacing taken over all axes, a box 1e18 long
    // and 1 wide asked ~1e12 points along its length for a count of 200: found by fuzzing.)
    bool spaced[3] = {ext.x > 0, ext.y > 0, ext.z > 0};
    double hs = 0;
    for (;;) {  // at most three passes: each removes an axis, and a single axis always holds a spacing
        double vol = 1;
        int k = 0;
        for (int a = 0; a < 3; ++a)
            if (spaced[a]) {
                vol *= ext[a];
                ++k;
            }
        if (k == 0) break;
        hs = RootN(vol / count, k);
        bool thin = false;
        for (int a = 0; a < 3; ++a)
            if (spaced[a] && double(ext[a]) < hs) {
                spaced[a] = false;
                thin = true;
            }
        if (!thin) break;
    }
    int n[3] = {1, 1, 1};
    for (int a = 0; a < 3; ++a)
        if (spaced[a]) n[a] = int(std::clamp(std::lround(double(ext[a]) / hs), 1L, long(count)));
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i)
                out->push_back({mn.x + ext.x * (i + 0.5f) / n[0], mn.y + ext.y * (j + 0.5f) / n[1],
                                mn.z + ext.z * (k + 0.5f) / n[2]});
    return {};
}

}  // namespace vorton
