// SPDX-License-Identifier: MIT
// The simulation flags of vorton-demo (SettingFlags, cli.h): one entry per flag, with its parser and the
// reason it can have no effect on a scene. A new Settings field gets its flag by adding one entry here.
#include <algorithm>

#include "cli.h"
#include "cli_values.h"

namespace vorton::demo {

namespace {

// --- Why a flag can have no effect (cli.h: SettingFlag::noEffect) -------------------------------------

std::string NeedsHeat(const io::Scene& sc) {
    return sc.settings.heat ? "" : "heat is off in this scene; turn it on with --heat or in the scene file";
}

std::string NeedsGaussianCore(const io::Scene& sc) {
    return io::HasGaussianCore(sc) ? "" : "the scene has no Gaussian ring or tube (core accounting applies to those)";
}

std::string NeedsRemesh(const io::Scene& sc) {
    return sc.settings.remeshInterval > 0 ? "" : "remeshing is off in this scene; turn it on with --remesh K";
}

std::string NeedsSfs(const io::Scene& sc) {
    if (sc.settings.remeshInterval <= 0) return NeedsRemesh(sc);
    return sc.settings.smagorinsky > 0 ? "" : "the SFS model is off in this scene; turn it on with --smagorinsky C";
}

std::string NeedsGridVelocity(const io::Scene& sc) {
    return sc.settings.velocityMethod != VelocityMethod::DirectVortons
               ? ""
               : "velocity is direct-vortons, which has no node velocity to relax towards";
}

std::string NeedsTree(const io::Scene& sc) {
    const VelocityMethod m = sc.settings.velocityMethod;
    if (m == VelocityMethod::TreeGrid || m == VelocityMethod::TreeVortons) return "";
    return std::string("velocity is ") + ToString(m) + "; only tree-grid and tree-vortons use the treecode";
}

std::string NeedsPoisson(const io::Scene& sc) {
    const VelocityMethod m = sc.settings.velocityMethod;
    if (m == VelocityMethod::Poisson) return "";
    return std::string("velocity is ") + ToString(m) + "; only poisson has a boundary condition";
}

std::string NeedsGridSources(const io::Scene& sc) {
    const VelocityMethod m = sc.settings.velocityMethod;
    if (m == VelocityMethod::DirectGrid || m == VelocityMethod::TreeGrid) return "";
    return std::string("velocity is ") + ToString(m) + "; only direct-grid and tree-grid regrid their sources";
}

std::string NeedsGravityUser(const io::Scene& sc) {
    // Gravity enters the baroclinic term and the motion of dynamic bodies (SPEC §6, §7), nothing else.
    if (sc.settings.buoyancy) return "";
    for (const BodyDesc& b : sc.bodies)
        if (b.mode == BodyMode::Dynamic) return "";
    return "gravity acts through buoyancy and dynamic bodies, and this scene has neither; turn buoyancy on "
           "with --buoyancy GAIN or in the scene file";
}

// --- Parsers ---------------------------------------------------------------------------------------------

Status Float(const std::string& flag, const std::string& v, float lo, float hi, bool openLo, float* out) {
    return ParseFloatIn(flag, v, lo, hi, openLo, out);
}

Status Int(const std::string& flag, const std::string& v, long lo, long hi, int* out) {
    long n = 0;
    Status st = ParseIntIn(flag, v, lo, hi, &n);
    if (st.ok()) *out = int(n);
    return st;
}

Status Substeps(const std::string& flag, const std::string& v, io::Scene* sc) {
    Settings& s = sc->settings;
    if (v == "off" || v == "auto") {
        s.adaptiveSubsteps = v == "auto";
        return {};
    }
    long n = 0;
    if (!ToLong(v, &n)) return Bad(flag, v, "expected auto, off or a sub-step cap in [1, 1024]");
    Status st = Int(flag, v, 1, 1024, &s.maxSubsteps);
    if (st.ok()) s.adaptiveSubsteps = true;
    return st;
}

// The fields the presets (--long-run, --classic) set.
bool SameDevices(const Settings& a, const Settings& b) {
    return a.integrator == b.integrator && a.remeshInterval == b.remeshInterval && a.remeshGrowth == b.remeshGrowth &&
           a.smagorinsky == b.smagorinsky && a.relaxation == b.relaxation;
}

using S = io::Scene;
using Str = const std::string&;

}  // namespace

const std::vector<SettingFlag>& SettingFlags() {
    static const std::vector<SettingFlag> flags = {
        {"steps", "K", "number of steps (default: the scene's)",
         [](Str f, Str v, S* s) { return Int(f, v, 0, 100000000, &s->steps); }, nullptr, false},
        {"dt", "S", "time step in s (default: the scene's, usually 1/30)",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1e3f, true, &s->dt); }, nullptr, false},
        {"threads", "T", "worker threads, 0 = all cores (results do not depend on it)",
         [](Str f, Str v, S* s) { return Int(f, v, 0, 256, &s->settings.threads); }, nullptr, true},
        {"velocity", "direct-vortons|direct-grid|tree-grid|tree-vortons|poisson", "velocity from vorticity (SPEC §3)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.velocityMethod); }, nullptr, false},
        {"mollify", "L|off", "auto-mollification length in grid cells (default 2)",
         [](Str f, Str v, S* s) { return ParseMollify(f, v, &s->settings.mollify); }, nullptr, true},
        {"theta", "X", "treecode opening criterion in [0, 2], 0 = exact (tree-grid, tree-vortons)",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 2.0f, false, &s->settings.theta); }, NeedsTree, true},
        {"leaf", "original|super", "treecode leaf layer (tree-grid, tree-vortons)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.leaf); }, NeedsTree, true},
        {"poisson-bc", "tight|expanded|free-space", "boundary of the Poisson solve (poisson)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.poissonBoundary); }, NeedsPoisson, true},
        {"regrid", "none|pic", "particle-in-cell regrid of the sources (direct-grid, tree-grid)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.regrid); }, NeedsGridSources, true},
        {"long-run", nullptr,
         "long-run configuration, the defaults (vorton-midpoint, remesh 5, growth 2, relaxation 0.3, smagorinsky "
         "0.17), over a scene's own choices; applied before the other flags, which override it",
         [](Str, Str, S* s) {
             UseLongRunDevices(&s->settings);
             return Status{};
         },
         nullptr, false, /*preset=*/true},
        {"classic", nullptr,
         "the seed article's pipeline without the long-run devices (euler, remesh 0, growth 0, relaxation 0, "
         "smagorinsky 0): cheaper, unstable over minutes; applied before the other flags, which override it",
         [](Str, Str, S* s) {
             UseClassicDevices(&s->settings);
             return Status{};
         },
         nullptr, false, /*preset=*/true},
        {"integrator", "euler|midpoint|vorton-midpoint", "advection: first or second order (vorton-midpoint: vortons only)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.integrator); }, nullptr, true},
        {"remesh", "K", "remesh the vortons onto the M4' lattice every K steps, 0 = off",
         [](Str f, Str v, S* s) { return Int(f, v, 0, 1000000, &s->settings.remeshInterval); }, nullptr, true},
        {"remesh-spacing", "H", "remesh lattice spacing in m, 0 = from the vorton volume",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1e6f, false, &s->settings.remeshSpacing); }, NeedsRemesh, true},
        {"remesh-threshold", "E", "remesh drops nodes below E of the typical node value, in [0, 0.1]",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 0.1f, false, &s->settings.remeshThreshold); }, NeedsRemesh, true},
        {"remesh-drop", "F", "remesh also drops the weakest nodes summing to F of the total, in [0, 0.1]",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 0.1f, false, &s->settings.remeshDropFraction); }, NeedsRemesh, true},
        {"remesh-growth", "G", "remesh keeps at most G x the vortons it found (coarser lattice beyond), 0 = off",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 8.0f, false, &s->settings.remeshGrowth); }, NeedsRemesh, true},
        {"remesh-filter", "S", "remesh lattice filter in [0, 1]: lattice-scale noise x (1 - S)",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1.0f, false, &s->settings.remeshFilter); }, NeedsRemesh, true},
        {"smagorinsky", "C", "Smagorinsky constant of the subgrid eddy viscosity at each remesh, 0 = off",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1.0f, false, &s->settings.smagorinsky); }, NeedsRemesh, true},
        {"sfs-model", "smagorinsky|wale|vms", "eddy viscosity of the SFS model (its constant: --smagorinsky)",
         [](Str f, Str v, S* s) { return ParseEnum(f, v, &s->settings.sfsModel); }, NeedsSfs, true},
        {"relaxation", "F", "relax vorticity directions towards curl u, F in [0, 1] per step, 0 = off",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1.0f, false, &s->settings.relaxation); }, NeedsGridVelocity, true},
        {"core-accounting", "on|off|auto",
         "Gaussian ring and tube cores sampled narrower by the kernel core, so the flow has the named core "
         "(default auto: when the scene remeshes)",
         [](Str f, Str v, S* s) {
             using C = io::Scene::CoreAccounting;
             if (v != "on" && v != "off" && v != "auto")
                 return Status::Invalid("--" + std::string(f) + " " + std::string(v) + ": expected on, off or auto");
             s->coreAccounting = v == "on" ? C::On : v == "off" ? C::Off : C::Auto;
             return Status{};
         },
         NeedsGaussianCore, false},
        {"viscosity", "NU", "kinematic viscosity in m^2/s, 0 = inviscid",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1e6f, false, &s->settings.viscosity); }, nullptr, true},
        {"heat", nullptr, "turn the temperature channel on (heat diffusion, --diffusivity)",
         [](Str, Str, S* s) {
             s->settings.heat = true;
             return Status{};
         },
         nullptr, false},
        {"diffusivity", "KAPPA", "thermal diffusivity in m^2/s (needs heat)",
         [](Str f, Str v, S* s) { return Float(f, v, 0.0f, 1e6f, false, &s->settings.diffusivity); }, NeedsHeat, true},
        {"buoyancy", "GAIN", "baroclinic buoyancy with this gain; turns heat on",
         [](Str f, Str v, S* s) {
             Status st = Float(f, v, -1e6f, 1e6f, false, &s->settings.buoyancyGain);
             if (st.ok()) s->settings.buoyancy = s->settings.heat = true;
             return st;
         },
         nullptr, true},
        {"gravity", "X,Y,Z", "gravity in m/s^2 (acts through buoyancy and dynamic bodies)",
         [](Str f, Str v, S* s) { return ParseVec(f, v, &s->settings.gravity); }, NeedsGravityUser, false},
        {"substeps", "auto|off|N", "adaptive sub-stepping (default auto: on, cap from the scene; N: cap)",
         Substeps, nullptr, false},
    };
    return flags;
}

const SettingFlag* FindSettingFlag(const std::string& key) {
    for (const SettingFlag& f : SettingFlags())
        if (key == f.key) return &f;
    return nullptr;
}

Status CheckEffect(const SettingFlag& flag, const std::string& value, const io::Scene& scene) {
    const std::string why = flag.noEffect ? flag.noEffect(scene) : std::string();
    if (why.empty()) return {};
    return Status::Invalid("--" + std::string(flag.key) + (flag.value ? " " + value : std::string()) + ": " + why);
}

Status ApplyOverride(const std::string& key, const std::string& value, io::Scene* scene) {
    const SettingFlag* f = FindSettingFlag(key);
    if (key == "velocity")
        return Status::Invalid("velocity=" + value + ": the entry's method sets the velocity (write " + value +
                               ":... instead)");
    if (!f || !f->compareKey || !f->value) return Status::Invalid(key + "=" + value + ": unknown setting");
    return f->apply("--" + key, value, scene);
}

Status ApplyOptions(const Options& o, io::Scene* scene, bool checkEffect) {
    // The demo sub-steps adaptively unless told not to (the library default is off; --substeps).
    scene->settings.adaptiveSubsteps = true;
    // Presets (--long-run, --classic) go first, wherever they stand, so that the other flags override them;
    // they contradict each other.
    std::string preset;
    for (const auto& [flag, value] : o.settings)
        if (flag->preset) {
            if (!preset.empty() && preset != flag->key)
                return Status::Invalid("--" + preset + " and --" + std::string(flag->key) + ": choose one preset");
            preset = flag->key;
        }
    for (int pass = 0; pass < 2; ++pass)
        for (const auto& [flag, value] : o.settings) {
            if (flag->preset != (pass == 0)) continue;
            const Settings before = scene->settings;
            Status st = flag->apply("--" + std::string(flag->key), value, scene);
            if (!st.ok()) return st;
            // A preset the scene already runs would do nothing.
            if (checkEffect && flag->preset && SameDevices(before, scene->settings))
                return Status::Invalid("--" + std::string(flag->key) + ": the scene already runs " +
                                       (preset == "classic" ? "the classic pipeline"
                                                            : "the long-run configuration (the defaults)") +
                                       "; nothing to change");
        }
    Status st = Validate(scene->settings);
    if (!st.ok() || !checkEffect) return st;
    for (const auto& [flag, value] : o.settings)
        if (!(st = CheckEffect(*flag, value, *scene)).ok()) return st;
    return CheckCounts(o, *scene);
}

Status CheckCounts(const Options& o, const io::Scene& scene) {
    // --vortons rescales the scene's vorton distributions and --tracers its tracer boxes
    // (io::BuildParticles); single vortons and emitters are never rescaled.
    const bool scalable = std::any_of(scene.vortons.begin(), scene.vortons.end(), [](const io::VortonDistribution& d) {
        return d.type != io::VortonDistribution::Type::Single;
    });
    if (o.vortons >= 0 && !scalable)
        return Bad("--vortons", std::to_string(o.vortons),
                   "this scene has no vorton distribution to rescale (its vortons come from emitters or single "
                   "vortons; change the emitter rate in the scene file)");
    long tracerBoxes = 0;
    for (const io::TracerDistribution& d : scene.tracers) tracerBoxes += d.count;
    if (o.tracers >= 0 && tracerBoxes == 0)
        return Bad("--tracers", std::to_string(o.tracers),
                   "this scene has no tracer box to rescale (its tracers come from emitters; change the emitter "
                   "rate in the scene file)");
    return {};
}

}  // namespace vorton::demo
