// SPDX-License-Identifier: MIT
#include "compare.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>

#include "frames.h"
#include "progress.h"
#include "render/renderer.h"
#include "run.h"

namespace vorton::demo {

namespace {

// Path history of the panels, in steps: long enough to show several wiggles of jerky motion.
constexpr int kComparePathLength = 96;

std::vector<std::string> Split(const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t p = s.find(sep, start);
        parts.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
        if (p == std::string::npos) return parts;
        start = p + 1;
    }
}

struct CompareRun {
    CompareSetting setting;
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<render::SceneRenderer> renderer;
    std::vector<float> jerk;  // RMS vorton jerk after each step; NaN while not yet defined.
    double jerkSum = 0;
    int jerkCount = 0;
};

// --- Small CPU drawing helpers for the jerk strip (straight alpha over an opaque image) ----------

void Blend(render::Image& img, int x, int y, render::Rgba c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    uint8_t* p = &img.rgba[(std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4];
    const int a = c.a;
    p[0] = uint8_t((c.r * a + p[0] * (255 - a) + 127) / 255);
    p[1] = uint8_t((c.g * a + p[1] * (255 - a) + 127) / 255);
    p[2] = uint8_t((c.b * a + p[2] * (255 - a) + 127) / 255);
}

void FillRect(render::Image& img, int x0, int y0, int w, int h, render::Rgba c) {
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) Blend(img, x, y, c);
}

void DrawLine(render::Image& img, int x0, int y0, int x1, int y1, render::Rgba c) {
    // Bresenham: integer steps only, so the strip is bit-reproducible.
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        Blend(img, x0, y0, c);
        if (x0 == x1 && y0 == y1) return;
        const int e2 = 2 * err;
        if (e2 >= dy) err += dy, x0 += sx;
        if (e2 <= dx) err += dx, y0 += sy;
    }
}

// 1, 2 or 5 times a power of ten, >= v: a readable full-scale value for the strip.
double NiceCeil(double v) {
    if (!(v > 0)) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= v) return m * p;
    return 10.0 * p;
}

// 95th percentile of the defined values (the strip's scale ignores the start-up transient).
double Percentile95(const std::vector<float>& series) {
    std::vector<float> v;
    for (float f : series)
        if (std::isfinite(f)) v.push_back(f);
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, std::size_t(double(v.size()) * 0.95));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
}

// Bottom strip: RMS jerk per step on a scale shared by all panels; the steps whose path lines are
// drawn are shaded lighter. Values above full scale are drawn at the top in red.
void DrawJerkStrip(render::Image& img, const std::vector<float>& series, double fullScale, int window, int scale) {
    const int m = 6 * scale, h = std::max(24, img.height / 5);
    const int x0 = m, w = img.width - 2 * m, y0 = img.height - h - m;
    FillRect(img, x0, y0, w, h, {0, 0, 0, 150});
    const int n = int(series.size());
    if (n < 2 || w < 4) return;
    auto xAt = [&](int i) { return x0 + int(std::lround(double(i) * (w - 1) / double(n - 1))); };
    const int xw = xAt(std::max(0, n - window));
    FillRect(img, xw, y0, x0 + w - xw, h, {255, 255, 255, 18});
    const int plotTop = y0 + 12 * scale, plotH = y0 + h - 2 - plotTop;
    bool have = false;
    int px = 0, py = 0;
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(series[i])) {
            have = false;
            continue;
        }
        const double t = std::min(1.0, double(series[i]) / fullScale);
        const int x = xAt(i), y = plotTop + plotH - int(std::lround(t * plotH));
        const render::Rgba c = series[i] > fullScale ? render::Rgba{255, 90, 70, 255} : render::Rgba{255, 196, 120, 255};
        if (have) DrawLine(img, px, py, x, y, c);
        Blend(img, x, y, c);
        px = x, py = y, have = true;
    }
    char text[96];
    std::snprintf(text, sizeof text, "rms jerk per step, 0..%g m/s^3", fullScale);
    if (render::TextWidth(text, scale) > w - 6 * scale) std::snprintf(text, sizeof text, "jerk 0..%g", fullScale);
    render::DrawText(img, x0 + 3 * scale, y0 + 2 * scale, text, {200, 200, 210, 255}, scale);
}

}  // namespace

Status ParseCompareList(const std::string& list, const io::Scene& scene, std::vector<CompareSetting>* out) {
    out->clear();
    for (const std::string& entry : Split(list, ',')) {
        if (entry.empty()) return Status::Invalid("--compare " + list + ": empty entry");
        const std::vector<std::string> parts = Split(entry, ':');
        CompareSetting cs;
        cs.label = entry;
        if (!Parse(parts[0], &cs.method))
            return Status::Invalid("--compare " + entry + ": unknown method \"" + parts[0] +
                                   "\" (direct-vortons, direct-grid, tree-grid, tree-vortons, poisson)");
        for (std::size_t i = 1; i < parts.size(); ++i) {
            const std::size_t eq = parts[i].find('=');
            if (eq == std::string::npos || eq == 0)
                return Status::Invalid("--compare " + entry + ": expected key=value, got \"" + parts[i] + "\"");
            cs.overrides.emplace_back(parts[i].substr(0, eq), parts[i].substr(eq + 1));
        }
        io::Scene probe = scene;
        Status st = ApplySetting(cs, &probe);
        // A key that cannot change this entry's run is an error, like its flag (cli.h).
        for (std::size_t k = 0; st.ok() && k < cs.overrides.size(); ++k)
            st = CheckEffect(*FindSettingFlag(cs.overrides[k].first), cs.overrides[k].second, probe);
        if (!st.ok()) return Status::Invalid("--compare " + entry + ": " + st.message);
        out->push_back(std::move(cs));
    }
    return {};
}

Status CheckBaseFlags(const Options& o, const io::Scene& scene, const std::vector<CompareSetting>& settings) {
    for (const auto& setting : o.settings) {
        // Named references, not a structured binding: clang 14 cannot capture a binding in the lambda below.
        const auto& flag = setting.first;
        const auto& value = setting.second;
        Status why;
        bool effective = false;
        for (const CompareSetting& cs : settings) {
            const bool overridden = std::any_of(cs.overrides.begin(), cs.overrides.end(),
                                                [&](const auto& kv) { return kv.first == flag->key; });
            if (overridden) continue;
            io::Scene sc = scene;
            ApplySetting(cs, &sc);  // checked by ParseCompareList
            const Status st = CheckEffect(*flag, value, sc);
            if (st.ok()) effective = true;
            if (!st.ok() && why.ok()) why = st;
        }
        if (effective) continue;
        if (!why.ok()) return Status::Invalid(why.message + " (in every --compare entry)");
        return Status::Invalid("--" + std::string(flag->key) + " " + value + ": every --compare entry sets " + flag->key);
    }
    return {};
}

Status ApplySetting(const CompareSetting& cs, io::Scene* scene) {
    scene->settings.velocityMethod = cs.method;
    for (const auto& kv : cs.overrides) {
        Status st = ApplyOverride(kv.first, kv.second, scene);
        if (!st.ok()) return st;
    }
    return Validate(scene->settings);
}

int RunCompare(const Options& o) {
    auto fail = [](const std::string& msg, int code) {
        std::fprintf(stderr, "vorton-demo: %s\n", msg.c_str());
        return code;
    };
    // (Flags that --compare has no use for were refused by ParseOptions.)
    io::Scene scene;
    Status st = PrepareScene(o, &scene);
    if (st.ok()) st = CheckCounts(o, scene);
    if (!st.ok()) return fail(st.message, 2);
    // Panels show vorton path lines only, so the scene's tracers are not simulated at all.
    scene.tracers.clear();
    std::vector<CompareSetting> settings;
    st = ParseCompareList(o.compare, scene, &settings);
    if (st.ok()) st = CheckBaseFlags(o, scene, settings);
    if (!st.ok()) return fail(st.message, 2);

    FrameDir out;
    st = out.Prepare(o.framesDir);
    if (!st.ok()) return fail(st.message, 2);
    std::string err;
    std::unique_ptr<render::GLContext> ctx = render::CreateOSMesaContext(o.width, o.height, &err);
    if (!ctx) {
        out.DiscardIfEmpty();
        return fail("cannot create the OSMesa rendering context: " + err, 2);
    }
    render::PathLineConfig paths;
    paths.vortonTracked = o.pathlines > 0 ? o.pathlines : 40;
    paths.tracerTracked = 1;
    paths.length = std::max(2, std::min(kComparePathLength, scene.steps + 1));

    std::vector<CompareRun> runs(settings.size());
    for (std::size_t i = 0; i < settings.size(); ++i) {
        io::Scene sc = scene;
        ApplySetting(settings[i], &sc);  // Checked by ParseCompareList.
        runs[i].setting = settings[i];
        runs[i].sim = io::CreateSimulation(sc, o.vortons, 0, &st);
        if (!runs[i].sim) {
            out.DiscardIfEmpty();
            return fail(settings[i].label + ": " + st.message, 2);
        }
        runs[i].renderer = std::make_unique<render::SceneRenderer>(*ctx, paths);
    }

    Progress progress(scene.steps * int(runs.size()), o.quiet);
    int done = 0;
    for (CompareRun& r : runs) {
        // Vorton path lines only: the tracked vortons (by identity, see PathSubset), no tracers.
        PathSubset subset(paths.vortonTracked);
        auto track = [&](bool remeshed) {
            subset.Update(r.sim->VortonPositions(), r.sim->VortonAges(), r.sim->Time(), remeshed);
            render::FrameInput h;
            h.vortonCount = subset.Slots();
            h.vx = subset.X().data();
            h.vy = subset.Y().data();
            h.vz = subset.Z().data();
            r.renderer->PushHistory(h);
        };
        track(false);
        for (int k = 0; k < scene.steps; ++k) {
            const StepStatus ss = r.sim->Step(scene.dt);
            if (!ss.ok()) {
                progress.Finish();
                out.DiscardIfEmpty();
                return fail(r.setting.label + ": step " + std::to_string(k + 1) + ": " + ss.status.message,
                            ss.status.code == StatusCode::NonFinite ? 3 : 2);
            }
            track(ss.remeshed);
            const Diagnostics d = r.sim->ComputeDiagnostics();
            r.jerk.push_back(d.jerkValid ? float(d.jerkRms) : std::nanf(""));
            // The label's number averages the steps whose path lines are drawn.
            if (d.jerkValid && k + 1 > scene.steps - paths.length) {
                r.jerkSum += d.jerkRms;
                ++r.jerkCount;
            }
            progress.Update(++done);
        }
    }
    progress.Finish();

    // One camera for all panels, framing the union of the drawn path lines (robustly: a vorton or two
    // flung away must not shrink the picture), looking slightly down so vertical wiggles show.
    std::vector<float> pts[3];
    double jerkScale = 0;
    for (const CompareRun& r : runs) {
        const render::PathLines& pl = r.renderer->VortonPaths();
        for (int sl = 0; sl < pl.Slots(); ++sl)
            for (int age = 0; age < pl.Size(); ++age) {
                float p[3];
                if (pl.Sample(sl, age, p))
                    for (int a = 0; a < 3; ++a) pts[a].push_back(p[a]);
            }
        jerkScale = std::max(jerkScale, Percentile95(r.jerk));
    }
    jerkScale = NiceCeil(1.1 * jerkScale);
    const Box box = pts[0].empty() ? ParticleBounds(*runs[0].sim, false, true) : RobustBounds(pts);
    constexpr float kFov = 40.0f, kPitch = 12.0f;
    render::Camera cam = render::FrameBounds(box.min, box.max, kFov, 235.0f, kPitch);
    // Leave the top ~10 % for the label and the bottom ~22 % for the jerk strip: back off so the
    // framed sphere fits 80 % of the height, and aim a little low so the picture sits higher.
    cam.distance /= 0.8f;
    const float viewH = 2.0f * cam.distance * std::tan(0.5f * kFov * 3.14159265f / 180.0f);
    cam.target[2] -= 0.07f * viewH;
    render::RenderOptions opt;
    opt.drawTracers = false;
    opt.drawTracerPaths = false;
    opt.vortonPointSize = 2.0f;
    opt.pathLineAlpha = 0.95f;
    opt.textScale = o.width >= 560 ? 2 : 1;
    std::vector<render::Image> panels;
    for (CompareRun& r : runs) {
        char jerk[96] = "";
        if (r.jerkCount > 0) {
            std::snprintf(jerk, sizeof jerk, "rms jerk %.3g m/s^3 (last %d steps)", r.jerkSum / r.jerkCount,
                          r.jerkCount);
            if (render::TextWidth(jerk, opt.textScale) > o.width - 8 * opt.textScale)
                std::snprintf(jerk, sizeof jerk, "rms jerk %.3g", r.jerkSum / r.jerkCount);
        }
        opt.overlayText = r.setting.label + (jerk[0] ? "\n" : "") + jerk;
        // Only the tracked vortons as points: they mark the heads of the path lines.
        render::FrameInput in = MakeFrameInput(*r.sim, box);
        const render::PathLines& pl = r.renderer->VortonPaths();
        std::vector<float> head[3];
        for (int sl = 0; sl < pl.Slots(); ++sl) {
            float p[3];
            if (pl.Sample(sl, 0, p))
                for (int a = 0; a < 3; ++a) head[a].push_back(p[a]);
        }
        in.vortonCount = int(head[0].size());
        in.vx = head[0].data();
        in.vy = head[1].data();
        in.vz = head[2].data();
        render::Image img = r.renderer->Render(in, cam, opt);
        if (img.empty()) {
            out.DiscardIfEmpty();
            return fail("rendering " + r.setting.label + " failed: " + r.renderer->LastError(), 2);
        }
        DrawJerkStrip(img, r.jerk, jerkScale, paths.length, opt.textScale);
        panels.push_back(std::move(img));
        if (o.hash) std::printf("state-hash %s: %016" PRIx64 "\n", r.setting.label.c_str(), r.sim->StateHash());
    }
    const int cols = int(std::min<std::size_t>(panels.size(), 4));
    render::Image sheet = render::ComposePanels(panels, cols);
    // A thin grey rule between neighbouring panels.
    for (int c = 1; c < cols; ++c) {
        const int x = c * o.width;
        for (int y = 0; y < sheet.height; ++y) {
            uint8_t* p = &sheet.rgba[(std::size_t(y) * sheet.width + x) * 4];
            p[0] = p[1] = p[2] = 90;
        }
    }
    st = out.WriteImage(sheet, "compare.png");
    if (!st.ok()) {
        out.DiscardIfEmpty();
        return fail(st.message, 2);
    }
    if (!o.quiet)
        std::printf("vorton-demo: wrote %d-panel comparison (%dx%d) to %scompare.png\n", int(panels.size()),
                    sheet.width, sheet.height, DirLabel(out.Path()).c_str());
    return 0;
}

}  // namespace vorton::demo
