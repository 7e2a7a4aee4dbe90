// SPDX-License-Identifier: MIT
// Tracer collisions (SPEC §7; article part 4, made deterministic as in part 12):
//
//   a tracer whose centre is inside or on a body (closer than a clearance far below any physical length)
//   is projected to the closest surface point plus that clearance, takes the surface velocity
//   v_s = v + Omega x (x' - c), and its momentum change dp = m_t (v_s - u) goes to the body:
//   J = -Sum dp,  L = -Sum (x' - c) x dp.
//
// Tracer mass m_t = rho0 * Settings::tracerVolume (the fluid volume one tracer stands for; automatic when
// 0). The sum over tracers is the seed's deterministic reduction: recursive halving with
// tbb::parallel_invoke, the two halves added in fixed order (core/parallel.h ReduceHalving), so the
// impulse has the same bits for any thread count; each task writes only its own tracers.
#include <algorithm>
#include <limits>
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/parallel.h"

namespace vorton::detail {

float TracerMass(BodyStage& sim) {
    const Settings& s = sim.settings;
    if (s.tracerVolume > 0.0f) return s.ambientDensity * s.tracerVolume;
    const std::size_t n = sim.tracers.pos.size();
    if (sim.tracerVolumeAuto == 0.0f && n > 0) {
        // Automatic: the axis-aligned box around the tracers (collapsed axes skipped) over their count.
        const auto ext = [](const std::vector<float>& v) {
            const auto mm = std::minmax_element(v.begin(), v.end());
            return double(*mm.second) - double(*mm.first);
        };
        double vol = 1.0;
        int active = 0;
        for (const std::vector<float>* c : {&sim.tracers.pos.x, &sim.tracers.pos.y, &sim.tracers.pos.z}) {
            const double e = ext(*c);
            if (e > 0) {
                vol *= e;
                ++active;
            }
        }
        // Capped at the largest float (tracers spread over 1e38 m gave inf; found by fuzzing).
        sim.tracerVolumeAuto = active ? float(std::min(vol / double(n), double(std::numeric_limits<float>::max()))) : 0.0f;
    }
    return s.ambientDensity * sim.tracerVolumeAuto;
}

void PrepareTracerContacts(BodyStage& sim, const BodyDesc& body, std::size_t index) {
    const std::size_t n = sim.tracers.pos.size();
    BodyScratch& bs = sim.bodyScratch;
    bs.tracerContacts.clear();
    if (n == 0) return;
    if (sim.tracers.vel.size() != n) sim.tracers.vel.resize(n);
    // "Touching" is closer than the clearance: a centre the float query puts just outside may lie just
    // inside in exact arithmetic, so it is projected too (to the clearance, far below physical lengths).
    const float clear = Clearance(body);
    const float reach = BoundingRadius(body) + clear;
    const Vec3 c = body.position;
    auto touching = [&](std::size_t i) {
        const Vec3 rel = sim.tracers.pos.get(i) - c;
        if (Dot(rel, rel) > reach * reach) return false;  // outside the bounding sphere
        return QuerySurface(body, sim.tracers.pos.get(i)).distance < clear;
    };
    if (index >= kMaskedBodies || bs.tracerMask.size() != n) {
        bs.tracerTouching.resize(n);
        ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) bs.tracerTouching[i] = touching(i);
        });
        CompactIndices(n, 4096, [&](std::size_t i) { return bs.tracerTouching[i] != 0; }, &bs.tracerContacts,
                       &bs.chunkCounts);
        return;
    }
    // Candidates: the tracers the flow pass found in the bounding sphere (positions have not changed since,
    // except those earlier bodies' collisions moved), in id order; the same test as the sweep decides.
    const std::uint8_t bit = std::uint8_t(1u << index);
    CompactIndices(n, 4096, [&](std::size_t i) { return (bs.tracerMask[i] & bit) != 0; }, &bs.candidates,
                   &bs.chunkCounts);
    if (!bs.movedTracers.empty()) {
        bs.candidates.insert(bs.candidates.end(), bs.movedTracers.begin(), bs.movedTracers.end());
        std::sort(bs.candidates.begin(), bs.candidates.end());
        bs.candidates.erase(std::unique(bs.candidates.begin(), bs.candidates.end()), bs.candidates.end());
    }
    const std::size_t m = bs.candidates.size();
    bs.tracerTouching.resize(m);
    ParallelChunks(m, 512, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) bs.tracerTouching[q] = touching(bs.candidates[q]);
    });
    for (std::size_t q = 0; q < m; ++q)
        if (bs.tracerTouching[q]) bs.tracerContacts.push_back(bs.candidates[q]);
}

void LinearizeTracerCollisions(const BodyStage& sim, const BodyDesc& body, float tracerMass,
                               BodyLinearization* lin) {
    const BodyScratch& bs = sim.bodyScratch;
    const std::size_t m = bs.tracerContacts.size();
    if (m == 0) return;
    const float clear = Clearance(body);
    const Vec3 c = body.position;
    const double mt = tracerMass;
    // dp = m_t (v + Omega x s - u):  J = -Sum dp = Sum m_t u - Sum m_t [I | -[s]x] X,
    //                                L = -Sum s x dp = Sum m_t s x u - Sum m_t [s]x [I | -[s]x] X.
    const BodyLinearization sum = ReduceHalving<BodyLinearization>(
        0, m, 1024,
        [&](std::size_t b, std::size_t e) {
            BodyLinearization l;
            for (std::size_t q = b; q < e; ++q) {
                const std::uint32_t i = bs.tracerContacts[q];
                const SurfacePoint sp = QuerySurface(body, sim.tracers.pos.get(i));
                const Vec3 xn = sp.contact + sp.normal * clear;
                const double s[3] = {double(xn.x) - c.x, double(xn.y) - c.y, double(xn.z) - c.z};
                const double u[3] = {sim.tracers.vel.x[i], sim.tracers.vel.y[i], sim.tracers.vel.z[i]};
                const double su[3] = {s[1] * u[2] - s[2] * u[1], s[2] * u[0] - s[0] * u[2],
                                      s[0] * u[1] - s[1] * u[0]};
                // [s]x and [s]x [s]x = s s^T - |s|^2 I.
                const double S[3][3] = {{0, -s[2], s[1]}, {s[2], 0, -s[0]}, {-s[1], s[0], 0}};
                const double s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
                for (int r = 0; r < 3; ++r) {
                    l.c[r] += mt * u[r];
                    l.c[3 + r] += mt * su[r];
                    l.A[r][r] -= mt;
                    for (int k = 0; k < 3; ++k) {
                        l.A[r][3 + k] += mt * S[r][k];  // -m [ -[s]x ]
                        l.A[3 + r][k] -= mt * S[r][k];  // -m [s]x
                        const double ss = s[r] * s[k] - (r == k ? s2 : 0.0);
                        l.A[3 + r][3 + k] += mt * ss;  // -m [s]x (-[s]x) = m [s]x [s]x
                    }
                }
            }
            return l;
        },
        [](const BodyLinearization& a, const BodyLinearization& b) {
            BodyLinearization r;
            for (int i = 0; i < 6; ++i) {
                r.c[i] = a.c[i] + b.c[i];
                for (int j = 0; j < 6; ++j) r.A[i][j] = a.A[i][j] + b.A[i][j];
            }
            return r;
        });
    for (int i = 0; i < 6; ++i) {
        lin->c[i] += sum.c[i];
        for (int j = 0; j < 6; ++j) lin->A[i][j] += sum.A[i][j];
    }
}

BodyExchange CollideTracers(BodyStage& sim, const BodyDesc& body, float tracerMass) {
    const BodyScratch& bs = sim.bodyScratch;
    const std::size_t m = bs.tracerContacts.size();
    if (m == 0) return {};
    const float clear = Clearance(body);
    const Vec3 c = body.position;
    const double mass = tracerMass;

    auto leaf = [&](std::size_t b, std::size_t e) {
        BodyExchange ex;
        for (std::size_t q = b; q < e; ++q) {
            const std::uint32_t i = bs.tracerContacts[q];
            const SurfacePoint sp = QuerySurface(body, sim.tracers.pos.get(i));
            const Vec3 xn = sp.contact + sp.normal * clear;
            const Vec3 vs = SurfaceVelocity(body, xn);
            const Vec3 u = sim.tracers.vel.get(i);
            sim.tracers.pos.set(i, xn);
            sim.tracers.vel.set(i, vs);
            ex.nonFinite |= !IsFinite(xn) || !IsFinite(vs);
            const double dp[3] = {mass * (double(vs.x) - u.x), mass * (double(vs.y) - u.y),
                                  mass * (double(vs.z) - u.z)};
            const double s[3] = {double(xn.x) - c.x, double(xn.y) - c.y, double(xn.z) - c.z};
            ex.linear[0] -= dp[0];
            ex.linear[1] -= dp[1];
            ex.linear[2] -= dp[2];
            ex.angular[0] -= s[1] * dp[2] - s[2] * dp[1];
            ex.angular[1] -= s[2] * dp[0] - s[0] * dp[2];
            ex.angular[2] -= s[0] * dp[1] - s[1] * dp[0];
            ++ex.contacts;
        }
        return ex;
    };
    const BodyExchange ex = ReduceHalving<BodyExchange>(0, m, 4096, leaf, Combine);
    if (ex.nonFinite) sim.bodyScratch.tracersFinite = false;
    // The bodies after this one must test the tracers it moved (their flow-pass candidacy is stale).
    sim.bodyScratch.movedTracers.insert(sim.bodyScratch.movedTracers.end(), bs.tracerContacts.begin(),
                                        bs.tracerContacts.end());
    return ex;
}

}  // namespace vorton::detail
