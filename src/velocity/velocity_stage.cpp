// SPDX-License-Identifier: MIT
// Velocity from vorticity (SPEC §2 steps 1-2, §3): grid fit, auto-mollification, method dispatch,
// sampling at particles. Particles outside the (robustly fitted) grid are evaluated by direct summation.
#include "velocity/velocity_stage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/finite.h"
#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "velocity/direct.h"

namespace vorton::detail {

namespace {

bool IsGridMethod(VelocityMethod m) {
    return m == VelocityMethod::DirectGrid || m == VelocityMethod::TreeGrid || m == VelocityMethod::Poisson;
}

// PIC regrid (the seed's Figure 5): splat alpha = omega V to the nodes and make one temporary source per
// node, so that sources and samples coincide and self-influence vanishes.
void BuildPicSources(const VortonSet& vortons, const Vec3Array& vpos, VelocityContext& vc) {
    const UniformGrid& g = vc.grid;
    Vec3Array& alpha = vc.picAlpha;
    alpha.resize(vpos.size());
    for (std::size_t i = 0; i < vpos.size(); ++i) {
        const float r = vortons.radius[i];
        alpha.set(i, vortons.vort.get(i) * (4.18879020478639f * r * r * r));
    }
    Vec3Array& nodeAlpha = vc.picNodeAlpha;
    nodeAlpha.assign(g.NodeCount(), 0.0f);
    SplatVec3(g, vpos, alpha, &nodeAlpha, &vc.splatBins);
    int k = 0;
    const double measure = g.CellMeasure(&k);
    const double nodeSpacing = k ? RootN(measure, k) : 0.0;  // (cell measure)^(1/k)
    const double nodeVolume = nodeSpacing * nodeSpacing * nodeSpacing;
    const float nodeRadius = k ? float(Cbrt(3.0 * nodeVolume / (4.0 * 3.14159265358979))) : 0.0f;
    const float rho = std::max(vc.coreLength, nodeRadius > 0.0f ? nodeRadius : 1e-6f);
    vc.picSources.resize(g.NodeCount());
    for (std::size_t n = 0; n < g.NodeCount(); ++n)
        vc.picSources.Set(n, vc.nodePositions.get(n), nodeAlpha.get(n) * float(1.0 / (4.0 * 3.14159265358979)), rho);
}

// Evaluates the field of `src` at targets with the method's evaluator (tree or direct); the tree evaluates
// only the targets flagged in need (when given).
void EvaluateAt(const Settings& s, VelocityContext& vc, const SourceSet& src, bool useTree, const Vec3Array& targets,
                Vec3Array* u, const std::uint8_t* need = nullptr, const UniformGrid* nodesOf = nullptr) {
    if (useTree)
        TreeVelocity(*vc.tree, src, s.theta, targets, u, need, nodesOf);
    else
        DirectVelocity(src, targets, u);
}

// The nodes the particles of this evaluation read (VelocityContext::nodeVelocity): the vortons' stencils when
// they sample the grid, the Jacobian's differences around them when stretching or relaxation read it there
// (at the vortons' positions: both run after the step's first evaluation, whose targets those are), and the
// tracers' stencils when they are sampled.
const std::uint8_t* NeededNodes(const Settings& s, const VelocityTargets& t, bool tracers, VelocityContext& vc) {
    // Tracers this dense (the reference load: 256 per node) read nearly every node: marking them would cost
    // more than the nodes it could skip, so every node is evaluated (the same bits either way).
    if (tracers && t.tracers->size() >= 4 * vc.grid.NodeCount()) return nullptr;
    const bool jacobian = s.stretching || s.relaxation > 0.0f;
    const bool vortonsSample = IsGridMethod(s.velocityMethod);
    vc.nodeMask.Reset(vc.grid);
    if (vortonsSample || jacobian) vc.nodeMask.Mark(t.vortons, jacobian);
    if (tracers) vc.nodeMask.Mark(*t.tracers, false);
    vc.nodeMask.Finish(&vc.nodeNeeded);
    return vc.nodeNeeded.data();
}

// Samples the node velocity at particles; those outside the velocity grid are evaluated directly. Returns
// true when every value written is finite (checked in the sampling pass: no separate scan of the output).
bool SampleParticles(const Settings& s, VelocityContext& vc, const Vec3Array& p, Vec3Array* u) {
    const std::size_t n = p.size();
    u->resize(n);
    std::vector<std::uint8_t>& outside = vc.outsideFlags;
    outside.resize(n);
    auto leaf = [&](std::size_t b, std::size_t e) {
        return InterpolateRange(vc.velocityGrid, vc.packedVelocity, p, b, e, u, outside.data());
    };
    auto combine = [](SampleCount l, const SampleCount& r) {
        l.outside += r.outside;
        l.nonFinite |= r.nonFinite;
        return l;
    };
    const SampleCount count = ReduceHalving<SampleCount>(0, n, 8192, leaf, combine);
    vc.outsideIndex.clear();
    if (count.outside == 0) return !count.nonFinite;
    for (std::size_t i = 0; i < n; ++i)
        if (outside[i]) vc.outsideIndex.push_back(std::uint32_t(i));
    Vec3Array& t = vc.scratchTargets;
    t.resize(vc.outsideIndex.size());
    for (std::size_t o = 0; o < vc.outsideIndex.size(); ++o) t.set(o, p.get(vc.outsideIndex[o]));
    DirectVelocity(vc.sources, t, &vc.scratchVelocity);
    bool finite = !count.nonFinite;
    for (std::size_t o = 0; o < vc.outsideIndex.size(); ++o) {
        // Outliers were summed directly, without the ambient flow the nodes carry: added here.
        const Vec3 v = vc.scratchVelocity.get(o) + s.ambientVelocity;
        u->set(vc.outsideIndex[o], v);
        finite = finite && IsFinite(v);
    }
    return finite;
}

void AddAmbient(Vec3 w, Vec3Array* u) {
    if (w == Vec3{0, 0, 0}) return;
    ParallelChunks(u->size(), 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) u->add(i, w);
    });
}

}  // namespace

UniformGrid FitVelocityGrid(const Vec3Array& vpos, const std::vector<float>& radius, const Vec3Array* tpos,
                            const float* tracerBox) {
    const float margin = radius.empty() ? 0.0f : *std::max_element(radius.begin(), radius.end());
    return FitGrid(vpos, tpos, std::max<std::size_t>(vpos.size(), 1), margin, tracerBox);
}

float MollifiedCoreLength(const Settings& s, const UniformGrid& grid) {
    int active = 0;
    const double measure = grid.CellMeasure(&active);
    const double h = active ? RootN(measure, active) : 0.0;
    // Capped at the largest float: a huge grid times a huge L would be inf, which the snapshot of the state
    // refuses (found by fuzzing); the field is the same (the core covers everything either way).
    return s.mollify > 0.0f ? float(std::min(double(s.mollify) * h, double(std::numeric_limits<float>::max()))) : 0.0f;
}

bool NodesReadAnywhere(const Settings& s, bool haveBodies) {
    return haveBodies || s.adaptiveSubsteps || (s.remeshInterval > 0 && s.smagorinsky > 0.0f);
}

bool SampleTracerVelocity(const Settings& settings, VelocityContext& vc, const Vec3Array& tpos, Vec3Array* ut,
                          double* ms) {
    PhaseTimer timer;
    const bool finite = SampleParticles(settings, vc, tpos, ut);
    *ms += timer.Lap();
    return finite;
}

void EvaluateVelocity(const Settings& s, const VortonSet& vortons, const VelocityTargets& t, VelocityContext& vc,
                      StageLog& log, bool deferTracers) {
    const Vec3Array& vpos = t.vortons;
    const Vec3Array* tpos = t.tracers;
    Vec3Array* uv = t.vortonVelocity;
    Vec3Array* ut = t.tracerVelocity;
    const std::vector<float>& radius = vortons.radius;
    PhaseTimer timer;
    const bool haveTracers = tpos && tpos->size() > 0;

    // 1. Grid around vortons and tracers, ~one cell per vorton, margin of one (largest) vorton radius.
    const bool boxKnown = haveTracers && t.tracerBox && t.tracerBox->valid;
    vc.grid = FitVelocityGrid(vpos, radius, haveTracers ? tpos : nullptr, boxKnown ? t.tracerBox->box : nullptr);
    // The box stays valid until the tracers move: the advection writes the new one, every other move (bodies,
    // appends, kills, restores) invalidates it. So vorton-midpoint's second fit, and the next step's first
    // fit, read it instead of the 256 000 tracers of the reference load (0.2 ms).
    vc.velocityGrid = vc.grid;
    vc.grid.NodePositions(&vc.nodePositions);

    // 2. Auto-mollification: core radius L * h with h the cell size (k-th root of the cell measure).
    vc.coreLength = MollifiedCoreLength(s, vc.grid);
    BuildSources(vpos, vortons.vort, radius, vc.coreLength, &vc.sources);
    log.times.ms[kPhaseGrid] += timer.Lap();

    const VelocityMethod m = s.velocityMethod;
    const bool tree = m == VelocityMethod::TreeGrid || m == VelocityMethod::TreeVortons;
    const bool pic = s.regrid == Regrid::Pic && (m == VelocityMethod::DirectGrid || m == VelocityMethod::TreeGrid);
    const SourceSet* src = &vc.sources;
    if (pic) {
        BuildPicSources(vortons, vpos, vc);
        src = &vc.picSources;
    }
    if (tree) {
        if (!vc.tree) vc.tree = CreateTreeCode();
        BuildTree(*vc.tree, *src, vc.grid, s.leaf);
        log.times.ms[kPhaseTree] += timer.Lap();
    }

    // 3. Node velocity (needed by grid methods, and by every method for tracers and the Jacobian).
    vc.hasNodeVelocity = false;
    vc.hasNodeJacobian = false;
    if (m == VelocityMethod::Poisson) {
        if (!vc.poisson) vc.poisson = CreatePoissonSolver();
        vc.poissonReport = PoissonVelocity(*vc.poisson, vpos, vortons.vort, radius, vc.sources, vc.grid,
                                           s.poissonBoundary, s.poissonTolerance, s.poissonMaxCycles,
                                           &vc.velocityGrid, &vc.nodeVelocity);
        vc.hasNodeVelocity = true;
    } else if (IsGridMethod(m) || haveTracers || (s.stretching && m != VelocityMethod::DirectVortons)) {
        // The treecode evaluates node by node: only the nodes something reads, unless a later stage may
        // read any node. (Direct-grid keeps every node: it is the slow reference, and its test reads them all.)
        const std::uint8_t* need =
            tree && !vc.nodesReadAnywhere ? NeededNodes(s, t, haveTracers && ut, vc) : nullptr;
        EvaluateAt(s, vc, *src, tree, vc.nodePositions, &vc.nodeVelocity, need, &vc.grid);
        vc.hasNodeVelocity = true;
    }
    if (vc.hasNodeVelocity) {
        AddAmbient(s.ambientVelocity, &vc.nodeVelocity);
        if (IsGridMethod(m) || (haveTracers && ut)) PackField(vc.nodeVelocity, &vc.packedVelocity);
    }

    // 4. Velocity at the vortons: evaluated there, or sampled from the grid.
    if (IsGridMethod(m)) {
        SampleParticles(s, vc, vpos, uv);
    } else {
        EvaluateAt(s, vc, vc.sources, tree, vpos, uv);
        AddAmbient(s.ambientVelocity, uv);
    }
    log.times.ms[kPhaseVelocity] += timer.Lap();
    // 5. Tracers always sample the grid (outside it: direct). Their finiteness is checked here, in the pass.
    log.verifiedFinite = 0;
    if (haveTracers && ut) {
        if (!deferTracers && SampleTracerVelocity(s, vc, *tpos, ut, &log.times.ms[kPhaseVelocity]))
            log.verifiedFinite = kCheckTracerVel;
    } else if (ut) {
        ut->resize(0);
    }
}

}  // namespace vorton::detail
