// SPDX-License-Identifier: MIT
// No-through / no-slip boundary condition on vortons (SPEC §7; article parts 3-4 of "Fluid Simulation for
// Video Games", the reference's scheme with its constants as settings):
//
//   a vorton closer to the surface than boundaryThickness * r is moved to  x' = x_c + l d,
//     x_c the closest surface point, l = max(r, its distance to the surface), d the unit vector
//     perpendicular to the relative flow v_rel = u(x_c) - v_body(x_c) in the plane of v_rel and the normal
//     n (on the fluid side, d . n >= 0), so that the vorton can cancel the whole relative flow at x_c;
//   the vorticity that cancels the relative flow at the contact point (no-through, no-slip) is its old
//   vorticity plus its share of the vortex sheet gamma = d x v_rel whose velocity jump removes the residual
//   slip v_rel (measured with the old vorticity in place):
//     omega_target = omega + a (d x v_rel) / V,   a = share V^(2/3)  (its lattice cross-section h^2, h^3 =
//     V), share = min(1, A_body / Sum_touching V^(2/3))  (vortons crowded at the surface share its area);
//   the temporal gain blends it with the old vorticity:  omega' = (1 - gain) omega + gain omega_target.
//   So vorticity the flow brings to the body is kept (only the slip is corrected), and the iteration over
//   steps converges to no slip at the contact points.
//   Fix: the reference made every touching vorton cancel the relative flow at its contact point by itself,
//   omega = 3 l^2 (d x v_rel) / r^3, i.e. a patch 4 pi l^2 = 4.8 h^2 per vorton: N touching vortons shed
//   ~5 sheets (and more where they crowd). Measured with it: an added mass 25x rho0 V / 2 on a neutrally
//   buoyant ball, far-field swirl against the spin of a spinning sphere, spin-down within a few steps.
//
// u(x_c) is this step's flow at the contact point: the node velocity interpolated there (direct summation of
// this step's sources where there is no node velocity), plus the flow the bodies induce by their motion
// (body_flow.cpp). Measured at the contact point, the whole shed layer's contribution is included, so the
// layer converges to the strength that cancels the relative flow rather than every vorton cancelling it
// alone (the reference's options "b"/"c" with the gain as damping).
//
// Spin term (weight `spin`): the normal component of a touching vorton's vorticity relaxes (same gain) to
// the body's normal vorticity 2 spin (Omega . n), the wall-normal vorticity being continuous across a
// no-slip wall; the induced flow of the body's rotation itself is body_flow.cpp.
//
// Momentum: the fluid's linear and angular momentum (about the body centre) are rho0 I and rho0 A with
//   I = 1/2 Sum s x alpha,   A = 1/3 Sum s x (s x alpha),   s = x - c,  alpha = omega V
// (Saffman, "Vortex Dynamics" §3.2; the invariants --stats reports about the origin). The vorticity a
// vorton sheds (alpha' - alpha at its new position s') changes them by rho0/2 s' x (alpha' - alpha) and
// rho0/3 s' x (s' x (alpha' - alpha)); the body receives exactly minus that, summed in double by
// deterministic recursive halving, so the exchange conserves both to round-off. By the impulse theorem
// (force on a body = -rho dI/dt) this is the pressure force of the shed vorticity: drag, and the Magnus
// lift of a spinning body. The move itself is a kinematic projection (like the advection it corrects) and
// transfers nothing: counting it would make every re-placement of a strong layer vorton kick the body.
// (A vorton's intrinsic spin I omega/2 would give the opposite torque: a spinning sphere would speed up.)
//
// Implicit coupling: the shed vorticity depends linearly on the body's velocities (for the placement held
// fixed), so LinearizeVortonBoundary gives the response (J, L) = c + A (v, Omega) that the body stage
// solves together with the body's inertia before ApplyVortonBoundary runs with the end-of-step velocities.
// Explicit coupling is unstable for bodies lighter than the fluid they drag along (added-mass effect).
#include <algorithm>
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/ieee_math.h"
#include "core/parallel.h"
#include "velocity/direct.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;

void Cross(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

// s x (s x a) in double.
void AngularTerm(const double s[3], const double a[3], double out[3]) {
    double c[3];
    Cross(s, a, c);
    Cross(s, c, out);
}

// Unit vector perpendicular to the relative flow, on the fluid side of the normal.
Vec3 PlacementDirection(Vec3 n, Vec3 vrel) {
    const float v = Length(vrel);
    if (!(v > 0.0f)) return n;
    const Vec3 vh = vrel / v;
    const Vec3 perp = n - vh * Dot(n, vh);
    const float p = Length(perp);
    if (p > 1e-4f) return perp / p;
    // Head-on flow: any direction perpendicular to it is tangent to the surface; take a fixed one.
    const Vec3 helper = std::fabs(vh.x) < 0.9f ? Vec3{1.0f, 0.0f, 0.0f} : Vec3{0.0f, 1.0f, 0.0f};
    Vec3 d = Cross(vh, helper);
    d = d / Length(d);
    return Dot(d, n) < 0.0f ? -d : d;
}

bool Touching(const BodyDesc& body, float reach, Vec3 x, float r, SurfacePoint* sp) {
    const float band = body.boundaryThickness * r;
    const Vec3 rel = x - body.position;
    const float far = reach + band;
    if (Dot(rel, rel) >= far * far) return false;  // cannot touch: skip the exact query
    *sp = QuerySurface(body, x);
    return sp->distance < band;
}

// Fluid velocity at the contact points of the touching vortons, without each vorton's own field.
void ContactVelocities(BodyStage& sim, BodyScratch& bs) {
    const VelocityContext& vc = sim.velocity;
    const std::size_t m = bs.contacts.size();
    const std::size_t n = sim.vortons.pos.size();
    const bool sourcesValid = vc.sources.size() == n;
    const bool grid = vc.hasNodeVelocity && vc.nodeVelocity.size() == vc.velocityGrid.NodeCount();
    bs.contactVelocity.resize(m);
    std::vector<std::uint8_t>& needDirect = bs.touching;  // reused: flags per contact now
    needDirect.assign(m, 0);
    ParallelChunks(m, 256, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const Vec3 xc = bs.contactPoint.get(k);
            if (grid && vc.velocityGrid.Contains(xc))
                bs.contactVelocity.set(k, Interpolate(vc.velocityGrid, vc.nodeVelocity, xc));
            else
                needDirect[k] = 1;
        }
    });
    bs.direct.clear();
    for (std::size_t k = 0; k < m; ++k)
        if (needDirect[k]) bs.direct.push_back(std::uint32_t(k));
    if (!bs.direct.empty()) {
        bs.directPoint.resize(bs.direct.size());
        for (std::size_t o = 0; o < bs.direct.size(); ++o)
            bs.directPoint.set(o, bs.contactPoint.get(bs.direct[o]));
        if (sourcesValid) {
            DirectVelocity(vc.sources, bs.directPoint, &bs.directVelocity);
        } else {
            bs.directVelocity.assign(bs.direct.size(), 0.0f);
        }
        for (std::size_t o = 0; o < bs.direct.size(); ++o)
            bs.contactVelocity.set(bs.direct[o], bs.directVelocity.get(o) + sim.settings.ambientVelocity);
    }
    // Add the flow every body induces by its motion.
    ParallelChunks(m, 256, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const Vec3 xc = bs.contactPoint.get(k);
            Vec3 u = bs.contactVelocity.get(k);
            for (const BodyInfo& other : sim.bodies)
                u += BodyFlowVelocity(other.desc, sim.settings.ambientVelocity, xc);
            bs.contactVelocity.set(k, u);
        }
    });
}

// Geometry of one contact for the body velocities in `body`: where the vorton goes and what it targets.
struct ContactPlan {
    SurfacePoint sp;
    Vec3 d, xn, vrel;
    float l = 0.0f, k = 0.0f;  // distance from the contact point; k = patch / V (target = k d x v_rel)
};

ContactPlan Plan(const BodyStage& sim, const BodyDesc& body, float clear, std::size_t k) {
    const BodyScratch& bs = sim.bodyScratch;
    const std::uint32_t i = bs.contacts[k];
    const float r = sim.vortons.radius[i];
    ContactPlan p;
    p.sp = QuerySurface(body, sim.vortons.pos.get(i));
    p.vrel = bs.contactVelocity.get(k) - SurfaceVelocity(body, p.sp.contact);
    p.d = PlacementDirection(p.sp.normal, p.vrel);
    p.l = std::max(r, p.sp.distance);
    p.xn = p.sp.contact + p.d * p.l;
    // Keep the centre strictly outside (a tangent placement on a flat face lands on the surface).
    const SurfacePoint check = QuerySurface(body, p.xn);
    if (check.distance < clear) p.xn = p.xn + check.normal * (clear - check.distance);
    // The vorton's share of the vortex sheet: patch a = share V^(2/3) (its lattice cross-section), k = a / V.
    p.k = bs.sheetShare / float(Cbrt(double(float(kFourThirdsPi) * r * r * r)));
    return p;
}

// [v]_x as a 3x3 matrix (row-major): [v]_x w = v x w.
void Skew(const double v[3], double m[3][3]) {
    m[0][0] = 0;
    m[0][1] = -v[2];
    m[0][2] = v[1];
    m[1][0] = v[2];
    m[1][1] = 0;
    m[1][2] = -v[0];
    m[2][0] = -v[1];
    m[2][1] = v[0];
    m[2][2] = 0;
}

void MatMul(const double a[3][3], const double b[3][3], double out[3][3]) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
}

BodyLinearization CombineLin(const BodyLinearization& a, const BodyLinearization& b) {
    BodyLinearization r;
    for (int i = 0; i < 6; ++i) {
        r.c[i] = a.c[i] + b.c[i];
        for (int j = 0; j < 6; ++j) r.A[i][j] = a.A[i][j] + b.A[i][j];
    }
    return r;
}

}  // namespace

void PrepareVortonContacts(BodyStage& sim, const BodyDesc& body) {
    const std::size_t n = sim.vortons.pos.size();
    BodyScratch& bs = sim.bodyScratch;
    bs.contacts.clear();
    if (n == 0) return;
    const float reach = BoundingRadius(body);
    // Which vortons touch (parallel flags, then compaction in id order).
    bs.touching.assign(n, 0);
    ParallelChunks(n, 2048, [&](std::size_t b, std::size_t e) {
        SurfacePoint sp;
        for (std::size_t i = b; i < e; ++i)
            bs.touching[i] = Touching(body, reach, sim.vortons.pos.get(i), sim.vortons.radius[i], &sp);
    });
    for (std::size_t i = 0; i < n; ++i)
        if (bs.touching[i]) bs.contacts.push_back(std::uint32_t(i));
    const std::size_t m = bs.contacts.size();
    if (m == 0) return;
    bs.contactPoint.resize(m);
    for (std::size_t k = 0; k < m; ++k)
        bs.contactPoint.set(k, QuerySurface(body, sim.vortons.pos.get(bs.contacts[k])).contact);
    ContactVelocities(sim, bs);
    // Sheet share: the touching vortons' patches V^(2/3) cover at most the body's surface; where they
    // over-cover it (vortons pushed together at the surface) they share it in proportion.
    double patches = 0.0;
    for (std::uint32_t i : bs.contacts) {
        const double r = sim.vortons.radius[i];
        const double side = Cbrt(kFourThirdsPi * r * r * r);
        patches += side * side;
    }
    bs.sheetShare = float(std::min(1.0, SurfaceArea(body) / patches));
}

void LinearizeVortonBoundary(const BodyStage& sim, const BodyDesc& body, BodyLinearization* lin) {
    const BodyScratch& bs = sim.bodyScratch;
    const std::size_t m = bs.contacts.size();
    if (m == 0) return;
    const float clear = Clearance(body);
    const Vec3 c = body.position;
    const double g = body.boundaryGain, rho0 = sim.settings.ambientDensity;
    // alpha' - alpha = V g (k d x (u - v - Omega x a) + n (2 spin Omega . n - omega . n)) with the
    // placement d held fixed, so
    //   d alpha / dX = -V g k [d]x [I | -[a]x],  J = -rho0/2 Sum [s']x (alpha' - alpha),
    //   L = -rho0/3 Sum [s']x [s']x (alpha' - alpha).
    const BodyLinearization sum = ReduceHalving<BodyLinearization>(
        0, m, 256,
        [&](std::size_t b, std::size_t e) {
            BodyLinearization l;
            for (std::size_t q = b; q < e; ++q) {
                const std::uint32_t i = bs.contacts[q];
                const ContactPlan p = Plan(sim, body, clear, q);
                const double r = sim.vortons.radius[i];
                const double vol = kFourThirdsPi * r * r * r;
                const double s[3] = {double(p.xn.x) - c.x, double(p.xn.y) - c.y, double(p.xn.z) - c.z};
                const Vec3 cp = p.sp.contact - c;
                const double a[3] = {cp.x, cp.y, cp.z};
                const double d[3] = {p.d.x, p.d.y, p.d.z};
                const Vec3 u = bs.contactVelocity.get(q);
                const Vec3 w = sim.vortons.vort.get(i);
                const Vec3 du = Cross(p.d, u);
                const Vec3 wn = p.sp.normal * Dot(w, p.sp.normal);
                // Constant part: alpha' - alpha at X = 0.
                const double c0[3] = {vol * g * (double(p.k) * du.x - wn.x),
                                      vol * g * (double(p.k) * du.y - wn.y),
                                      vol * g * (double(p.k) * du.z - wn.z)};
                // Spin term 2 spin (Omega . n) n: d alpha / dOmega += V g 2 spin n n^T.
                const double nn[3] = {p.sp.normal.x, p.sp.normal.y, p.sp.normal.z};
                const double fs = vol * g * 2.0 * body.spin;
                double S[3][3], S2[3][3], D[3][3], Aa[3][3], DA[3][3];
                Skew(s, S);
                MatMul(S, S, S2);
                Skew(d, D);
                Skew(a, Aa);
                MatMul(D, Aa, DA);
                const double f = vol * g * p.k;  // d alpha / dv = -f D, d alpha / dOmega = f D [a]x
                for (int row = 0; row < 3; ++row) {
                    double cj = 0, cl = 0;
                    for (int t = 0; t < 3; ++t) {
                        cj += S[row][t] * c0[t];
                        cl += S2[row][t] * c0[t];
                    }
                    l.c[row] -= rho0 / 2.0 * cj;
                    l.c[3 + row] -= rho0 / 3.0 * cl;
                    for (int col = 0; col < 3; ++col) {
                        double sjD = 0, sjDA = 0, slD = 0, slDA = 0;
                        for (int t = 0; t < 3; ++t) {
                            sjD += S[row][t] * D[t][col];
                            sjDA += S[row][t] * DA[t][col];
                            slD += S2[row][t] * D[t][col];
                            slDA += S2[row][t] * DA[t][col];
                        }
                        double sjN = 0, slN = 0;
                        for (int t = 0; t < 3; ++t) {
                            sjN += S[row][t] * nn[t] * nn[col];
                            slN += S2[row][t] * nn[t] * nn[col];
                        }
                        // J = -rho0/2 S (c0 - f D v + f D [a]x Omega + fs n n^T Omega), L likewise with S^2.
                        l.A[row][col] += rho0 / 2.0 * f * sjD;
                        l.A[row][3 + col] -= rho0 / 2.0 * (f * sjDA + fs * sjN);
                        l.A[3 + row][col] += rho0 / 3.0 * f * slD;
                        l.A[3 + row][3 + col] -= rho0 / 3.0 * (f * slDA + fs * slN);
                    }
                }
            }
            return l;
        },
        CombineLin);
    *lin = CombineLin(*lin, sum);
}

BodyExchange ApplyVortonBoundary(BodyStage& sim, const BodyDesc& body) {
    const BodyScratch& bs = sim.bodyScratch;
    const std::size_t m = bs.contacts.size();
    if (m == 0) return {};
    const float clear = Clearance(body);
    const Vec3 c = body.position;
    const float gain = body.boundaryGain;
    const double rho0 = sim.settings.ambientDensity;
    // Move and reassign each touching vorton; each task writes only its own vortons. The plans are made
    // before any vorton moves (they read only the contact's own vorton).
    auto leaf = [&](std::size_t b, std::size_t e) {
        BodyExchange ex;
        for (std::size_t q = b; q < e; ++q) {
            const std::uint32_t i = bs.contacts[q];
            const ContactPlan p = Plan(sim, body, clear, q);
            const float r = sim.vortons.radius[i];
            const Vec3 w = sim.vortons.vort.get(i);
            // Correction that cancels the residual slip, and the normal component relaxed to the body's.
            const Vec3 n = p.sp.normal;
            const Vec3 change =
                Cross(p.d, p.vrel) * p.k + n * (2.0f * body.spin * Dot(body.angularVelocity, n) - Dot(w, n));
            const Vec3 wn = w + change * gain;
            sim.vortons.pos.set(i, p.xn);
            sim.vortons.vort.set(i, wn);
            // Impulse and angular impulse of the vorticity change at the new position, in double.
            const double vol = kFourThirdsPi * double(r) * r * r;
            const double s1[3] = {double(p.xn.x) - c.x, double(p.xn.y) - c.y, double(p.xn.z) - c.z};
            const double da[3] = {(double(wn.x) - w.x) * vol, (double(wn.y) - w.y) * vol,
                                  (double(wn.z) - w.z) * vol};
            double di[3], dl[3];
            Cross(s1, da, di);
            AngularTerm(s1, da, dl);
            for (int t = 0; t < 3; ++t) {
                ex.linear[t] -= rho0 * 0.5 * di[t];
                ex.angular[t] -= rho0 / 3.0 * dl[t];
            }
            ++ex.contacts;
        }
        return ex;
    };
    return ReduceHalving<BodyExchange>(0, m, 512, leaf, Combine);
}

}  // namespace vorton::detail
