// SPDX-License-Identifier: MIT
// Simulation::Step: the pipeline of SPEC §2, one stage per line (RunStep), with the bookkeeping around
// the stages in named helpers below it: the finiteness check after every stage (StepRun::Check), the
// adaptive sub-steps (simulation/substeps.h), the tracers' work overlapped with the vorton physics
// (StepRun::PhysicsAndAdvection) and the body impulses summed over sub-steps (ImpulseSum).
#include <cmath>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include <oneapi/tbb/parallel_invoke.h>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/finite.h"
#include "core/fp_env.h"
#include "core/timer.h"
#include "particles/advect.h"
#include "particles/emitters.h"
#include "particles/remesh.h"
#include "particles/tracer_scalars.h"
#include "physics/baroclinic.h"
#include "physics/combustion.h"
#include "physics/pse.h"
#include "physics/relaxation.h"
#include "physics/stretching.h"
#include "simulation/diagnostics.h"
#include "simulation/simulation_impl.h"
#include "simulation/substeps.h"
#include "velocity/velocity_stage.h"

namespace vorton {

namespace {

using detail::kCheckAges;
using detail::kCheckAll;
using detail::kCheckMotion;
using detail::kCheckScalars;
using detail::kCheckStrength;
using detail::kCheckTracerPos;
using detail::kCheckTracerVel;

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

/// The body impulses of a step split into sub-steps: the sum over the sub-steps (nothing to do unsplit,
/// where the body stage's own impulse is the step's).
class ImpulseSum {
public:
    ImpulseSum(std::size_t bodies, int subs) : mSum(subs > 1 ? bodies : 0) {}
    void Add(const std::vector<BodyInfo>& bodies) {
        for (std::size_t b = 0; b < mSum.size(); ++b) {
            const BodyImpulse& i = bodies[b].impulse;
            BodyImpulse& acc = mSum[b];
            acc.linear = acc.linear + i.linear;
            acc.angular = acc.angular + i.angular;
            acc.linearFromVortons = acc.linearFromVortons + i.linearFromVortons;
            acc.angularFromVortons = acc.angularFromVortons + i.angularFromVortons;
            acc.heat += i.heat;
            acc.vortonContacts += i.vortonContacts;
            acc.tracerContacts += i.tracerContacts;
        }
    }
    void Store(std::vector<BodyInfo>& bodies) const {
        for (std::size_t b = 0; b < mSum.size(); ++b) bodies[b].impulse = mSum[b];
    }

private:
    std::vector<BodyImpulse> mSum;
};

/// One step in progress: the (sub-)step length, the stages' data, and the finiteness bookkeeping.
class StepRun {
public:
    StepRun(Simulation::Impl& sim, float step, StepStatus& status)
        : s(sim), set(sim.settings), dt(step), h(step), result(status) {
        // With Euler steps the tracers' whole share of a (sub-)step, sampling the node velocity and moving,
        // needs nothing the vorton stages compute: it runs alongside them (PhysicsAndAdvection).
        overlap = set.integrator != Integrator::Midpoint && s.tracers.Count() > 0;
    }

    /// Checks the groups the last stage wrote (less those it verified itself in its own pass): NonFinite
    /// naming the item, the step, the sub-step and the stage ends the step. False when the step must end.
    bool Check(const char* stage, unsigned groups) {
        if (result.ok()) result.status = CheckFinite(groups & ~s.log.verifiedFinite, stage);
        s.log.verifiedFinite = 0;
        return result.ok();
    }

    /// 1-2. Grid, mollification and velocity from vorticity at vortons, nodes (and tracers, unless their
    /// sampling overlaps the vorton physics).
    bool Velocity() {
        detail::EvaluateVelocity(s, overlap);
        return Check("velocity", kCheckMotion | (overlap ? 0u : unsigned(kCheckTracerVel)));
    }

    /// Adaptive sub-stepping (simulation/substeps.h): stages 1-7 run subs times with dt / subs; the first
    /// sub-step reuses the evaluation of the step's start. Jerk, emission and tracer scalars run once per
    /// step with dt.
    void PlanSubsteps() {
        if (set.adaptiveSubsteps) subs = detail::EstimateSubsteps(s, dt).substeps;
        result.substeps = subs;
        h = subs == 1 ? dt : dt / float(subs);
    }

    /// 3-5. The vorton physics in pipeline order (src/physics), then 6. advection of vortons and tracers.
    /// With the overlap, the tracers sample the node velocity and move alongside the vorton physics (short
    /// loops over few vortons that leave a thread idle; the tracer passes are long), and the results are
    /// checked afterwards in pipeline order: the bits are those of the serial order.
    bool PhysicsAndAdvection() {
        if (!overlap) {
            if (!(result.status = VortonPhysics()).ok()) return false;
            detail::Advect(set, s.velocity, s.log, s.vortons, s.tracers, h);
            return Check("advection", kCheckMotion | kCheckTracerPos);
        }
        bool velOk = true, posOk = false;
        double ms[2] = {0.0, 0.0};
        Status physics;
        tbb::parallel_invoke(
            [&] {
                velOk = detail::SampleTracerVelocity(set, s.velocity, s.tracers.pos, &s.tracers.vel, &ms[0]);
                if (velOk) posOk = detail::AdvectTracers(s.tracers, h, &ms[1]);
            },
            [&] { physics = VortonPhysics(); });
        s.log.times.ms[kPhaseVelocity] += ms[0];
        s.log.times.ms[kPhaseAdvectTracers] += ms[1];
        s.log.verifiedFinite = velOk ? unsigned(kCheckTracerVel) : 0u;
        if (!Check("velocity", kCheckTracerVel)) return false;
        if (!(result.status = physics).ok()) return false;
        detail::MoveVortons(set, s.velocity, s.log, s.vortons, s.tracers, h);  // the tracers moved above
        s.log.verifiedFinite = posOk ? unsigned(kCheckTracerPos) : 0u;
        return Check("advection", kCheckMotion | kCheckTracerPos);
    }

    /// 7. Fluid-body interaction, then body update (src/bodies; timed as kPhaseBodies inside).
    bool Bodies(ImpulseSum& impulses) {
        if (s.bodies.empty()) return true;
        detail::BodyStage stage = detail::BodyStageOf(s);
        result.status = detail::StepBodies(stage, h);
        if (!Check("bodies", kCheckAll & ~(kCheckAges | kCheckScalars))) return false;
        impulses.Add(s.bodies);
        return true;
    }

    /// 8. Emit and kill particles (particles/emitters.h).
    bool Emit() {
        if (!s.vortons.HasAges() && !s.tracers.HasAges()) return true;  // no emitter was ever added
        detail::PhaseTimer timer;
        detail::EmitAndKill(set, s.step, s.time, s.emitters, s.vortons, s.tracers, dt, &result.capacityReached);
        s.log.times.ms[kPhaseEmit] += timer.Lap();
        return Check("emit", kCheckAll & ~kCheckScalars);
    }

    /// 9. Long-run regularity: every remeshInterval steps the vortons are remeshed onto the lattice
    /// (particles/remesh.h).
    bool Remesh() {
        if (set.remeshInterval <= 0) return true;
        detail::PhaseTimer timer;
        // No new vorton inside a body (the bodies' shapes at the end of the step).
        const detail::SolidTest solid = [&](const Vec3& x) {
            for (const BodyInfo& b : s.bodies)
                if (Length(x - b.desc.position) <= detail::BoundingRadius(b.desc) &&
                    detail::QuerySurface(b.desc, x).distance < 0.0f)
                    return true;
            return false;
        };
        const detail::RemeshReport r =
            detail::RemeshIfDue(set, s.step, dt, &s.velocity, s.vortons, s.remesh, &s.remeshState,
                                detail::NaturalPopulation(s.emitters, s.time + dt), s.bodies.empty() ? nullptr : &solid);
        s.log.times.ms[kPhaseRemesh] += timer.Lap();
        result.remeshed = r.ran;
        return !r.ran || Check("remesh", kCheckMotion | kCheckStrength | kCheckAges);
    }

    /// The tracer scalars for rendering, sampled from the final vortons of the step.
    bool SampleScalars() {
        detail::PhaseTimer timer;
        detail::SampleTracerScalars(set, s.vortons, s.tracers, s.tracerScalarGrid, s.log);
        s.log.times.ms[kPhaseEmit] += timer.Lap();
        return Check("emit", kCheckScalars);
    }

    Simulation::Impl& s;
    const Settings& set;
    const float dt;
    float h;  ///< The (sub-)step.
    int sub = 0, subs = 1;
    bool overlap = false;
    StepStatus& result;

private:
    // NonFinite naming the item, the step (and sub-step when split) and the stage, or Ok.
    Status CheckFinite(unsigned groups, const char* stage) const {
        const std::string item = detail::FirstNonFiniteItem(s, groups);
        if (item.empty()) return {};
        std::string where = " at step " + std::to_string(s.step + 1);
        if (subs > 1) where += " (sub-step " + std::to_string(sub + 1) + " of " + std::to_string(subs) + ")";
        return {StatusCode::NonFinite, "non-finite " + item + where + " after stage '" + stage + "'"};
    }

    // One physics stage: skipped entirely when disabled (no time, no buffers: pay for what you use), timed,
    // and its vortons checked (it reads and writes vortons only, so the check may run alongside the tracers).
    template <class Run>
    bool Physics(Status& st, bool enabled, int phase, const char* name, Run&& run) {
        if (!enabled) return true;
        detail::PhaseTimer timer;
        run();
        s.log.times.ms[phase] += timer.Lap();
        st = CheckFinite(kCheckStrength, name);
        return st.ok();
    }

    // 3-5 in pipeline order: stretching, baroclinic, combustion, PSE of vorticity, PSE of heat.
    Status VortonPhysics() {
        Status st;
        const bool pse = set.viscosity > 0.0f;
        Physics(st, set.stretching, kPhaseStretching, "stretching",
                [&] { detail::Stretch(set, s.velocity, s.vortons, s.physics, h); }) &&
            Physics(st, set.relaxation > 0.0f, kPhaseStretching, "relaxation",
                    [&] { detail::RelaxVorticity(set, s.velocity, s.vortons, s.physics); }) &&
            Physics(st, set.buoyancy && set.buoyancyGain != 0.0f, kPhaseBaroclinic, "baroclinic",
                    [&] { detail::Baroclinic(set, s.velocity.grid, s.vortons, s.physics, h); }) &&
            Physics(st, set.combustion, kPhaseCombustion, "combustion",
                    [&] { detail::Combust(set, s.vortons, h); }) &&
            Physics(st, pse, kPhasePse, "pse", [&] { detail::DiffuseVorticity(set, s.vortons, s.physics, h); }) &&
            Physics(st, set.heat && set.diffusivity > 0.0f, kPhaseHeat, "heat",
                    [&] { detail::DiffuseHeat(set, s.vortons, s.physics, h, pse); });
        return st;
    }
};

// The pipeline of SPEC §2 for one step; each line a stage, every stage checked before the next runs.
void RunStep(Simulation::Impl& s, float dt, StepStatus& result) {
    // Which node velocities this step's stages read (velocity_stage.h); "every node" again after the step,
    // for callers that evaluate the velocity outside a step and read the nodes themselves.
    struct NodesRead {
        detail::VelocityContext& vc;
        ~NodesRead() { vc.nodesReadAnywhere = true; }
    } nodesRead{s.velocity};
    s.velocity.nodesReadAnywhere = detail::NodesReadAnywhere(s.settings, !s.bodies.empty());
    StepRun run(s, dt, result);
    if (!run.Velocity()) return;  // 1-2. grid, velocity
    run.PlanSubsteps();
    ImpulseSum impulses(s.bodies.size(), run.subs);
    for (run.sub = 0; run.sub < run.subs; ++run.sub) {
        if (run.sub > 0 && !run.Velocity()) return;  // 1-2 again for each later sub-step
        if (!run.PhysicsAndAdvection()) return;        // 3-5. stretching ... heat, 6. advection
        if (!run.Bodies(impulses)) return;             // 7. bodies
    }
    impulses.Store(s.bodies);
    detail::UpdateJerk(s, dt);  // jerk metric from the new positions (SPEC §8)
    if (!run.Emit()) return;    // 8. emit and kill
    if (!run.Remesh()) return;  // 9. remesh (long-run regularity)
    run.SampleScalars();        // tracer scalars for rendering
}

}  // namespace

StepStatus Simulation::Step(float dt) {
    Impl& s = *mImpl;
    StepStatus result;
    if (!(std::isfinite(dt) && dt > 0)) {
        result.status = Status::Invalid("dt = " + Num(dt) + ": must be finite and > 0");
        return result;
    }
    // A failed step left non-finite values (or, out of memory, inconsistent arrays) in the state: refuse to
    // compute with them (no stage ever sees a NaN input) until RestoreSnapshot replaces the state.
    if (!s.failed.ok()) {
        result.status = {s.failed.code, "the state is unusable since an earlier step (" + s.failed.message +
                                            "); restore a snapshot to continue"};
        return result;
    }
    s.log.times = PhaseTimes{};
    detail::ScopedFpEnv fpEnv;  // the calling thread computes under the same environment as the workers
    // Out of memory in the middle of a step (an emitter asking for more particles than the machine holds)
    // leaves arrays of different lengths: reported, and the state refused like a non-finite one (the library
    // never throws).
    try {
        s.arena->execute([&] { RunStep(s, dt, result); });
    } catch (const std::bad_alloc&) {
        result.status = {StatusCode::CapacityReached, "out of memory at step " + std::to_string(s.step + 1) + " (" +
                                                          std::to_string(s.vortons.Count()) + " vortons, " +
                                                          std::to_string(s.tracers.Count()) + " tracers)"};
        s.failed = result.status;
    }
    if (result.status.code == StatusCode::NonFinite) s.failed = result.status;
    s.step += 1;
    s.time += dt;
    return result;
}

}  // namespace vorton
