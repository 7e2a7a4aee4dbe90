// SPDX-License-Identifier: MIT
// Command-line parsing for vorton-demo: the demo's own flags (DemoFlags), the loop over argv, --help, and
// the checks of flags that cannot take effect together. Every error names the flag and the value (exit 2).
//
// Hand-written rather than CLI11 (Debian libcli11-dev 2.1.2, tried for issue 17): its Range check lets
// `--theta nan` through silently, reports `--steps x` as "Value x not in range", prints two-line messages,
// and the --compare keys would still need these parsers, so one value would be checked two ways.
#include "cli.h"

#include <cstdio>

#include "cli_values.h"

namespace vorton::demo {

namespace {

using Vals = const std::vector<std::string>&;
using Str = const std::string&;

Status Dir(Str flag, Str v, std::string* out) {
    if (v.empty()) return Bad(flag, "\"\"", "expected a directory");
    *out = v;
    return {};
}

Status IntInto(Str flag, Str v, long lo, long hi, int* out) {
    long n = 0;
    Status st = ParseIntIn(flag, v, lo, hi, &n);
    if (st.ok()) *out = int(n);
    return st;
}

Status Video(Str flag, Str v, Options* o) {
    const std::size_t dot = v.rfind('.');
    const std::string ext = dot == std::string::npos ? "" : v.substr(dot + 1);
    if (ext != "mp4" && ext != "webm" && ext != "gif") return Bad(flag, v, "expected a file ending in .mp4, .webm or .gif");
    o->video = v;
    return {};
}

Status Fps(Str flag, Str v, Options* o) {
    float f = 0;
    Status st = ParseFloatIn(flag, v, 0.0f, 1000.0f, true, &f);
    if (st.ok()) o->fps = v;
    return st;
}

// Flags that only matter when frames are rendered, and those --compare has no use for.
const char* const kRenderFlags[] = {"--frames", "--every", "--size", "--pathlines", "--camera", "--video", "--fps"};
const char* const kNotWithCompare[] = {"--every", "--camera", "--video", "--fps", "--tracers", "--stats",
                                       "--save-every", "--restore", "--no-render", "--velocity"};
const char* const kInfoFlags[] = {"--help", "--version", "--list-scenes"};

std::string Value(int argc, char** argv, Str flag) {
    // The value as written, for messages: the token after the last occurrence of the flag.
    for (int i = argc - 2; i >= 1; --i)
        if (flag == argv[i]) return std::string(" ") + argv[i + 1];
    return "";
}

Status CheckCombinations(int argc, char** argv, const Options& o) {
    auto has = [&](const char* f) { return o.given.count(f) > 0; };
    for (const char* info : kInfoFlags)
        if (has(info) && o.given.size() > 1)
            return Status::Invalid(std::string(info) + ": give it alone (it prints and exits; other options would have no effect)");
    for (const char* f : kRenderFlags)
        if (has(f) && has("--no-render"))
            return Status::Invalid(f + Value(argc, argv, f) + ": no effect with --no-render (nothing is rendered)");
    if (has("--fps") && !has("--video"))
        return Status::Invalid("--fps" + Value(argc, argv, "--fps") + ": sets the frame rate of --video; give --video FILE too");
    if (!o.compare.empty()) {
        for (const char* f : kNotWithCompare) {
            if (!has(f)) continue;
            const std::string why = std::string(f) == "--velocity"  ? "every --compare entry names its own method"
                                    : std::string(f) == "--tracers" ? "--compare draws vorton path lines only (no tracers are simulated)"
                                                                    : "has no effect with --compare (one image of one run per setting)";
            return Status::Invalid(f + Value(argc, argv, f) + ": " + why);
        }
    }
    return {};
}

}  // namespace

const std::vector<DemoFlag>& DemoFlags() {
    static const std::vector<DemoFlag> flags = {
        {"--scene", "NAME|FILE.json", 1, "scene (built-in names map to scenes/NAME.json; see --list-scenes)",
         [](Str, Vals v, Options* o) {
             o->scene = v[0];
             return Status{};
         }},
        {"--vortons", "N", 1, "rescale the scene's vorton distributions to about N vortons",
         [](Str f, Vals v, Options* o) { return ParseIntIn(f, v[0], 1, 50000000, &o->vortons); }},
        {"--tracers", "M", 1, "rescale the scene's tracer boxes to about M tracers",
         [](Str f, Vals v, Options* o) { return ParseIntIn(f, v[0], 0, 100000000, &o->tracers); }},
        {"--stats", "FILE.jsonl", 1, "one JSON line per step (plot with tools/plot_stats.py)",
         [](Str, Vals v, Options* o) {
             o->statsPath = v[0];
             return Status{};
         }},
        {"--hash", nullptr, 0, "print the state hash after the run (last line)",
         [](Str, Vals, Options* o) {
             o->hash = true;
             return Status{};
         }},
        {"--quiet", nullptr, 0, "no progress and no summary lines",
         [](Str, Vals, Options* o) {
             o->quiet = true;
             return Status{};
         }},
        {"--save-every", "K DIR", 2, "write DIR/snapshot_<step>.vsnap every K steps",
         [](Str f, Vals v, Options* o) {
             Status st = IntInto(f, v[0], 1, 100000000, &o->saveEvery);
             if (st.ok() && v[1].empty()) return Bad(f, v[0] + " \"\"", "expected a directory");
             o->saveDir = v[1];
             return st;
         }},
        {"--restore", "FILE", 1,
         "continue from a snapshot (same scene and flags): --steps more steps,\nnumbered from the snapshot's step",
         [](Str f, Vals v, Options* o) {
             if (v[0].empty()) return Bad(f, "\"\"", "expected a snapshot file");
             o->restorePath = v[0];
             return Status{};
         }},
        {"--no-render", nullptr, 0, "simulate only (no frames, no video)",
         [](Str, Vals, Options* o) {
             o->noRender = true;
             return Status{};
         }},
        {"--video", "FILE.mp4|.webm|.gif", 1,
         "pipe the frames to ffmpeg (a separate program) as they are rendered;\nno PNGs on disk unless --frames is given too",
         [](Str f, Vals v, Options* o) { return Video(f, v[0], o); }},
        {"--fps", "F", 1, "frames per second of --video (default 30 / K of --every: real time at dt 1/30)",
         [](Str f, Vals v, Options* o) { return Fps(f, v[0], o); }},
        {"--frames", "DIR", 1, "PNG frames DIR/frame_00000.png (default frames/, initial state then every K-th step)",
         [](Str f, Vals v, Options* o) { return Dir(f, v[0], &o->framesDir); }},
        {"--every", "K", 1, "render every K-th step (default 1, or steps/150 rounded up for long runs)",
         [](Str f, Vals v, Options* o) { return IntInto(f, v[0], 1, 1000000, &o->every); }},
        {"--size", "WxH", 1, "frame size (default 640x480)",
         [](Str f, Vals v, Options* o) { return ParseSize(f, v[0], &o->width, &o->height); }},
        {"--pathlines", "N", 1, "path lines of N vortons and N tracers (default 256; 40 vortons with --compare; 0 = none)",
         [](Str f, Vals v, Options* o) { return IntInto(f, v[0], 0, 1000000, &o->pathlines); }},
        {"--camera", "orbit|fixed", 1, "orbiting (default) or fixed camera",
         [](Str f, Vals v, Options* o) {
             if (v[0] != "orbit" && v[0] != "fixed") return Bad(f, v[0], "expected orbit or fixed");
             o->camera = v[0];
             return Status{};
         }},
        {"--compare", "LIST", 1,
         "e.g. direct-vortons,tree-grid:mollify=off,tree-grid:mollify=2: one run per\nsetting "
         "(method[:key=value...]), one image DIR/compare.png of labelled panels",
         [](Str f, Vals v, Options* o) {
             if (v[0].empty()) return Bad(f, "\"\"", "expected a comma-separated list of methods");
             o->compare = v[0];
             return Status{};
         }},
        {"--list-scenes", nullptr, 0, "the built-in scenes and what each shows",
         [](Str, Vals, Options* o) {
             o->info = Options::Info::ListScenes;
             return Status{};
         }},
        {"--version", nullptr, 0, "library version, compiler, build type, the ISA the kernels run on",
         [](Str, Vals, Options* o) {
             o->info = Options::Info::Version;
             return Status{};
         }},
        {"--help", nullptr, 0, "this text",
         [](Str, Vals, Options* o) {
             o->info = Options::Info::Help;
             return Status{};
         }},
    };
    return flags;
}

std::string UsageText() {
    std::string t = "usage: vorton-demo [options]   (every option either takes effect or is an error saying why)\n";
    auto line = [&](const std::string& left, const char* help) {
        std::string l = "  " + left;
        const std::size_t col = 30;
        l += l.size() < col ? std::string(col - l.size(), ' ') : "\n" + std::string(col, ' ');
        for (const char* p = help; *p; ++p) l += *p == '\n' ? "\n" + std::string(col, ' ') : std::string(1, *p);
        t += l + "\n";
    };
    t += "Simulation (over the scene file's settings):\n";
    for (const SettingFlag& f : SettingFlags())
        line("--" + std::string(f.key) + (f.value ? " " + std::string(f.value) : ""), f.help);
    t += "Output and rendering:\n";
    for (const DemoFlag& f : DemoFlags()) line(std::string(f.name) + (f.value ? " " + std::string(f.value) : ""), f.help);
    t += "--compare keys: ";
    bool first = true;
    for (const SettingFlag& f : SettingFlags())
        if (f.compareKey) t += (first ? "" : " ") + std::string(f.key), first = false;
    t += " (each as its flag)\n";
    t += "Exit codes: 0 ok, 2 invalid input (or output not writable, or ffmpeg missing for --video),\n"
         "3 the simulation became non-finite.\n";
    return t;
}

Status ParseOptions(int argc, char** argv, Options* o) {
    io::Scene scratch;  // values of simulation flags are checked here already, before any scene is loaded
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        const std::string name = flag == "-h" ? "--help" : flag;
        if (!o->given.insert(name).second) return Status::Invalid(name + ": given twice");
        const SettingFlag* sf = name.rfind("--", 0) == 0 ? FindSettingFlag(name.substr(2)) : nullptr;
        if (sf) {
            std::string v;
            if (sf->value) {
                if (i + 1 >= argc) return Status::Invalid(flag + ": missing value");
                v = argv[++i];
            }
            Status st = sf->apply(flag, v, &scratch);
            if (!st.ok()) return st;
            o->settings.emplace_back(sf, v);
            continue;
        }
        const DemoFlag* df = nullptr;
        for (const DemoFlag& f : DemoFlags())
            if (name == f.name) df = &f;
        if (!df) return Status::Invalid(flag + ": unknown option (see --help)");
        if (i + df->arity >= argc)
            return Status::Invalid(flag + (df->arity == 1 ? ": missing value" : ": expected " + std::string(df->value)));
        std::vector<std::string> values(argv + i + 1, argv + i + 1 + df->arity);
        i += df->arity;
        Status st = df->parse(flag, values, o);
        if (!st.ok()) return st;
    }
    // With --video, PNG frames are written only when --frames asks for them.
    o->writeFrames = o->video.empty() || o->given.count("--frames");
    return CheckCombinations(argc, argv, *o);
}

}  // namespace vorton::demo
