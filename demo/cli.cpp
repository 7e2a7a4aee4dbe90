// SPDX-License-Identifier: MIT
// Command-line parsing for vorton-demo. Every error names the flag and the value (exit code 2).
#include "cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>

namespace vorton::demo {

namespace {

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
    if (f < lo || f > hi || (openLo && f == lo))
        return Bad(flag, v, "out of range " + std::string(openLo ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) + "]");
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

template <class E>
Status ParseEnum(const std::string& flag, const std::string& v, E* out) {
    if (!Parse(v, out)) return Bad(flag, v, "unknown name");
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

const std::set<std::string> kValueFlags = {
    "--scene",      "--steps",  "--dt",     "--threads",     "--velocity",    "--mollify", "--vortons",
    "--tracers",    "--viscosity", "--integrator", "--stats", "--theta",      "--leaf",    "--poisson-bc",
    "--regrid",     "--diffusivity", "--gravity", "--buoyancy", "--frames",   "--every",   "--size",
    "--pathlines",  "--camera", "--compare", "--substeps", "--restore"};

}  // namespace

const char* UsageText() {
    return "usage: vorton-demo [options]\n"
           "  --scene NAME|FILE.json   scene (built-in names map to scenes/NAME.json)\n"
           "  --steps K  --dt S  --threads T  --vortons N  --tracers M\n"
           "  --velocity direct-vortons|direct-grid|tree-grid|tree-vortons|poisson\n"
           "  --mollify L|off  --theta X  --leaf original|super  --poisson-bc tight|expanded|free-space\n"
           "  --regrid none|pic  --integrator euler|midpoint  --viscosity NU  --diffusivity KAPPA\n"
           "  --gravity X,Y,Z  --buoyancy GAIN\n"
           "  --stats FILE.jsonl  --hash  --no-render  --quiet\n"
           "  --substeps auto|off|N   adaptive sub-stepping (default auto: on, cap from the scene; N: cap)\n"
           "  --save-every K DIR      write DIR/snapshot_<step>.vsnap every K steps\n"
           "  --restore FILE          continue from a snapshot (same scene and flags): --steps more steps,\n"
           "                          numbered from the snapshot's step\n"
           "  --frames DIR  --every K  --size WxH  --pathlines N  --camera orbit|fixed\n"
           "      frames go to DIR/frame_00000.png (initial state, then every K-th step; default\n"
           "      DIR frames, K 1, or steps/150 rounded up for long runs; size 640x480; N 256 vortons\n"
           "      and 256 tracers, 40 vortons per panel with --compare; 0 = no path lines)\n"
           "  --compare LIST   e.g. direct-vortons,tree-grid:mollify=off,tree-grid:mollify=2\n"
           "      one run per setting (method[:key=value...], keys: velocity mollify theta leaf\n"
           "      poisson-bc regrid integrator viscosity threads); writes DIR/compare.png\n"
           "Exit codes: 0 ok, 2 invalid input (or frames not writable), 3 the simulation became non-finite.\n";
}

Status ParseOptions(int argc, char** argv, Options* o) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        auto value = [&](std::string* v) -> Status {
            if (i + 1 >= argc) return Status::Invalid(flag + ": missing value");
            *v = argv[++i];
            return {};
        };
        std::string v;
        Status st;
        long n = 0;
        float f = 0;
        if (flag == "--help" || flag == "-h") {
            o->help = true;
        } else if (flag == "--hash") {
            o->hash = true;
        } else if (flag == "--no-render") {
            o->noRender = true;
        } else if (flag == "--quiet") {
            o->quiet = true;
        } else if (flag == "--save-every") {
            // Two values: the period and the directory.
            if (i + 2 >= argc) return Status::Invalid(flag + ": expected K DIR");
            const std::string k = argv[++i], dir = argv[++i];
            if (!(st = ParseIntIn(flag, k, 1, 100000000, &n)).ok()) return st;
            if (dir.empty()) return Bad(flag, k + " \"\"", "expected a directory");
            o->saveEvery = int(n);
            o->saveDir = dir;
        } else if (!kValueFlags.count(flag)) {
            return Status::Invalid(flag + ": unknown option (see --help)");
        } else if (!(st = value(&v)).ok()) {
            return st;
        } else if (flag == "--scene") {
            o->scene = v;
        } else if (flag == "--steps") {
            if (!(st = ParseIntIn(flag, v, 0, 100000000, &n)).ok()) return st;
            o->steps = int(n);
        } else if (flag == "--dt") {
            if (!(st = ParseFloatIn(flag, v, 0.0f, 1e3f, true, &f)).ok()) return st;
            o->dt = f;
        } else if (flag == "--threads") {
            if (!(st = ParseIntIn(flag, v, 0, 256, &n)).ok()) return st;
            o->threads = int(n);
        } else if (flag == "--velocity") {
            VelocityMethod m;
            if (!(st = ParseEnum(flag, v, &m)).ok()) return st;
            o->velocity = m;
        } else if (flag == "--mollify") {
            if (!(st = ParseMollify(flag, v, &f)).ok()) return st;
            o->mollify = f;
        } else if (flag == "--vortons") {
            if (!(st = ParseIntIn(flag, v, 1, 50000000, &n)).ok()) return st;
            o->vortons = n;
        } else if (flag == "--tracers") {
            if (!(st = ParseIntIn(flag, v, 0, 100000000, &n)).ok()) return st;
            o->tracers = n;
        } else if (flag == "--viscosity") {
            if (!(st = ParseFloatIn(flag, v, 0.0f, 1e6f, false, &f)).ok()) return st;
            o->viscosity = f;
        } else if (flag == "--integrator") {
            Integrator m;
            if (!(st = ParseEnum(flag, v, &m)).ok()) return st;
            o->integrator = m;
        } else if (flag == "--theta") {
            if (!(st = ParseFloatIn(flag, v, 0.0f, 2.0f, false, &f)).ok()) return st;
            o->theta = f;
        } else if (flag == "--leaf") {
            LeafMode m;
            if (!(st = ParseEnum(flag, v, &m)).ok()) return st;
            o->leaf = m;
        } else if (flag == "--poisson-bc") {
            PoissonBoundary m;
            if (!(st = ParseEnum(flag, v, &m)).ok()) return st;
            o->poissonBc = m;
        } else if (flag == "--regrid") {
            Regrid m;
            if (!(st = ParseEnum(flag, v, &m)).ok()) return st;
            o->regrid = m;
        } else if (flag == "--diffusivity") {
            if (!(st = ParseFloatIn(flag, v, 0.0f, 1e6f, false, &f)).ok()) return st;
            o->diffusivity = f;
        } else if (flag == "--gravity") {
            Vec3 g;
            if (!(st = ParseVec(flag, v, &g)).ok()) return st;
            o->gravity = g;
        } else if (flag == "--buoyancy") {
            if (!(st = ParseFloatIn(flag, v, -1e6f, 1e6f, false, &f)).ok()) return st;
            o->buoyancy = f;
        } else if (flag == "--substeps") {
            if (v == "off") {
                o->substepsOff = true;
            } else if (v != "auto") {
                if (!ToLong(v, &n)) return Bad(flag, v, "expected auto, off or a sub-step cap in [1, 1024]");
                if (!(st = ParseIntIn(flag, v, 1, 1024, &n)).ok()) return st;
                o->maxSubsteps = int(n);
            }
        } else if (flag == "--restore") {
            if (v.empty()) return Bad(flag, "\"\"", "expected a snapshot file");
            o->restorePath = v;
        } else if (flag == "--stats") {
            o->statsPath = v;
        } else if (flag == "--frames") {
            if (v.empty()) return Bad(flag, "\"\"", "expected a directory");
            o->framesDir = v;
        } else if (flag == "--every") {
            if (!(st = ParseIntIn(flag, v, 1, 1000000, &n)).ok()) return st;
            o->every = int(n);
        } else if (flag == "--size") {
            const std::size_t x = v.find('x');
            long w = 0, h = 0;
            if (x == std::string::npos || !ToLong(v.substr(0, x), &w) || !ToLong(v.substr(x + 1), &h))
                return Bad(flag, v, "expected WxH, e.g. 640x480");
            if (w < 16 || h < 16 || w > 8192 || h > 8192) return Bad(flag, v, "width and height must be in [16, 8192]");
            o->width = int(w);
            o->height = int(h);
        } else if (flag == "--pathlines") {
            if (!(st = ParseIntIn(flag, v, 0, 1000000, &n)).ok()) return st;
            o->pathlines = int(n);
        } else if (flag == "--camera") {
            if (v != "orbit" && v != "fixed") return Bad(flag, v, "expected orbit or fixed");
            o->camera = v;
        } else if (flag == "--compare") {
            if (v.empty()) return Bad(flag, "\"\"", "expected a comma-separated list of methods");
            o->compare = v;
        } else {
            return Status::Invalid(flag + ": unknown option (see --help)");
        }
    }
    if (!o->compare.empty() && (o->saveEvery > 0 || !o->restorePath.empty()))
        return Status::Invalid("--compare " + o->compare + ": cannot be combined with --save-every or --restore");
    return {};
}

Status ApplyOverride(const std::string& key, const std::string& value, io::Scene* scene) {
    Settings& s = scene->settings;
    const std::string flag = "--" + key;
    Status st;
    float f = 0;
    if (key == "mollify") {
        st = ParseMollify(flag, value, &f);
        if (st.ok()) s.mollify = f;
    } else if (key == "theta") {
        st = ParseFloatIn(flag, value, 0.0f, 2.0f, false, &f);
        if (st.ok()) s.theta = f;
    } else if (key == "leaf") {
        st = ParseEnum(flag, value, &s.leaf);
    } else if (key == "poisson-bc") {
        st = ParseEnum(flag, value, &s.poissonBoundary);
    } else if (key == "regrid") {
        st = ParseEnum(flag, value, &s.regrid);
    } else if (key == "integrator") {
        st = ParseEnum(flag, value, &s.integrator);
    } else if (key == "viscosity") {
        st = ParseFloatIn(flag, value, 0.0f, 1e6f, false, &f);
        if (st.ok()) s.viscosity = f;
    } else if (key == "velocity") {
        st = ParseEnum(flag, value, &s.velocityMethod);
    } else if (key == "threads") {
        long n = 0;
        st = ParseIntIn(flag, value, 0, 256, &n);
        if (st.ok()) s.threads = int(n);
    } else {
        st = Status::Invalid(key + "=" + value + ": unknown setting");
    }
    return st;
}

Status ApplyOptions(const Options& o, io::Scene* scene) {
    Settings& s = scene->settings;
    if (o.steps) scene->steps = *o.steps;
    if (o.dt) scene->dt = *o.dt;
    if (o.threads) s.threads = *o.threads;
    if (o.velocity) s.velocityMethod = *o.velocity;
    if (o.mollify) s.mollify = *o.mollify;
    if (o.viscosity) s.viscosity = *o.viscosity;
    if (o.integrator) s.integrator = *o.integrator;
    if (o.theta) s.theta = *o.theta;
    if (o.leaf) s.leaf = *o.leaf;
    if (o.poissonBc) s.poissonBoundary = *o.poissonBc;
    if (o.regrid) s.regrid = *o.regrid;
    if (o.diffusivity) s.diffusivity = *o.diffusivity;
    if (o.gravity) s.gravity = *o.gravity;
    if (o.buoyancy) {
        s.buoyancy = true;
        s.heat = true;
        s.buoyancyGain = *o.buoyancy;
    }
    // The demo sub-steps adaptively unless told not to (the library default is off).
    s.adaptiveSubsteps = !o.substepsOff;
    if (o.maxSubsteps) s.maxSubsteps = *o.maxSubsteps;
    return Validate(s);
}

}  // namespace vorton::demo
