// SPDX-License-Identifier: MIT
// Adaptive sub-stepping estimate (see substeps.h for the limits and their sources).
#include "simulation/substeps.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bodies/body_geometry.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

double MaxOf(double a, double b) { return std::max(a, b); }

// max over nodes of the Frobenius norm of the central-difference Jacobian (one-sided at faces, zero along
// collapsed axes): the same differences as NodeJacobian, reduced without storing the nine fields.
double MaxNodeGradient(const UniformGrid& g, const Vec3Array& u) {
    const std::vector<float>* comp[3] = {&u.x, &u.y, &u.z};
    return ReduceHalving<double>(
        0, std::size_t(g.nodes[2]), 1,
        [&](std::size_t kb, std::size_t ke) {
            double m = 0.0;
            for (int k = int(kb); k < int(ke); ++k)
                for (int j = 0; j < g.nodes[1]; ++j)
                    for (int i = 0; i < g.nodes[0]; ++i) {
                        const int idx[3] = {i, j, k};
                        double sum = 0.0;
                        for (int b = 0; b < 3; ++b) {
                            if (g.Collapsed(b)) continue;
                            int lo[3] = {i, j, k}, hi[3] = {i, j, k};
                            lo[b] = std::max(idx[b] - 1, 0);
                            hi[b] = std::min(idx[b] + 1, g.nodes[b] - 1);
                            const std::size_t il = g.Index(lo[0], lo[1], lo[2]), ih = g.Index(hi[0], hi[1], hi[2]);
                            const double inv = 1.0 / (double(hi[b] - lo[b]) * g.cell[b]);
                            for (int a = 0; a < 3; ++a) {
                                const double d = (double((*comp[a])[ih]) - (*comp[a])[il]) * inv;
                                sum += d * d;
                            }
                        }
                        m = std::max(m, sum);
                    }
            return std::sqrt(m);
        },
        MaxOf);
}

}  // namespace

SubstepEstimate EstimateSubsteps(const Simulation::Impl& sim, float dt) {
    SubstepEstimate e;
    const std::size_t n = sim.vortons.pos.size();
    if (n == 0) return e;
    const Settings& set = sim.settings;
    const VelocityContext& vc = sim.velocity;

    // h: smallest active cell edge; a degenerate grid falls back to the smallest core radius.
    double h = std::numeric_limits<double>::infinity();
    bool active = false;
    for (int a = 0; a < 3; ++a)
        if (!vc.grid.Collapsed(a) && vc.grid.cell[a] > 0.0f) {
            h = std::min(h, double(vc.grid.cell[a]));
            active = true;
        }
    const double core = double(vc.coreLength);
    auto coreOf = [&](std::size_t i) { return std::max(core, double(sim.vortons.radius[i])); };
    if (!active) {
        h = ReduceHalving<double>(
            0, n, 4096,
            [&](std::size_t b, std::size_t end) {
                double m = std::numeric_limits<double>::infinity();
                for (std::size_t i = b; i < end; ++i) m = std::min(m, coreOf(i));
                return m;
            },
            [](double a, double b) { return std::min(a, b); });
    }
    e.cell = h;

    // U: induced speed of the vortons (ambient flow translates everything together) and body surfaces.
    const Vec3 w = set.ambientVelocity;
    // G (b): each vorton's own core, sqrt(2)/3 |omega| (r/rho)^3.
    struct Pair {
        double speed = 0.0, core = 0.0;
    };
    const Pair p = ReduceHalving<Pair>(
        0, n, 4096,
        [&](std::size_t b, std::size_t end) {
            Pair r;
            for (std::size_t i = b; i < end; ++i) {
                const Vec3 u = sim.vortons.vel.get(i);
                const double ux = double(u.x) - w.x, uy = double(u.y) - w.y, uz = double(u.z) - w.z;
                r.speed = std::max(r.speed, std::sqrt(ux * ux + uy * uy + uz * uz));
                const double q = double(sim.vortons.radius[i]) / coreOf(i);
                r.core = std::max(r.core, double(Length(sim.vortons.vort.get(i))) * q * q * q);
            }
            return r;
        },
        [](const Pair& a, const Pair& b) { return Pair{std::max(a.speed, b.speed), std::max(a.core, b.core)}; });
    double speed = p.speed;
    for (const BodyInfo& b : sim.bodies) {
        const BodyDesc& d = b.desc;
        speed = std::max(speed, double(Length(d.velocity - w)) + double(Length(d.angularVelocity)) * BoundingRadius(d));
    }
    double gradient = std::sqrt(2.0) / 3.0 * p.core;
    // G (a): the grid Jacobian of the node velocity.
    if (vc.hasNodeVelocity && vc.nodeVelocity.size() == vc.velocityGrid.NodeCount())
        gradient = std::max(gradient, MaxNodeGradient(vc.velocityGrid, vc.nodeVelocity));
    e.speed = speed;
    e.gradient = gradient;
    e.cfl = speed * double(dt) / h;
    e.gradientNumber = gradient * double(dt);

    const double need = std::max(e.cfl / double(set.substepCfl), e.gradientNumber / double(set.substepGradient));
    if (!(need > 1.0)) return e;  // also NaN (cannot happen: the state was checked finite)
    if (need > double(set.maxSubsteps)) {
        e.substeps = set.maxSubsteps;
        e.capped = true;
    } else {
        e.substeps = std::max(1, int(std::ceil(need)));
    }
    return e;
}

}  // namespace vorton::detail
