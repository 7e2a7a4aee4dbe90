// SPDX-License-Identifier: MIT
#include "frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace vorton::demo {

namespace fs = std::filesystem;

namespace {

// Quantiles of the robust bounds: 1 particle in 500 on each side may leave the view.
constexpr double kQuantile = 0.002;
constexpr float kPad = 0.05f;        // Padding, fraction of the largest extent.
constexpr float kMinSide = 0.10f;    // Smallest side, fraction of the largest extent.
constexpr float kEase = 0.1f;        // Fraction of the gap to the target closed per step.
constexpr float kOrbitDegPerFrame = 0.5f;

void QuantileRange(std::vector<float>& v, float* lo, float* hi) {
    // nth_element returns the k-th order statistic, a value that does not depend on how ties are
    // ordered, so the bounds are deterministic.
    const std::size_t n = v.size();
    const std::size_t k = std::min(n - 1, std::size_t(double(n) * kQuantile));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    *lo = v[k];
    std::nth_element(v.begin(), v.begin() + long(n - 1 - k), v.end());
    *hi = v[n - 1 - k];
}

}  // namespace

Box RobustBounds(std::vector<float> (&v)[3]) {
    Box b;
    for (int a = 0; a < 3; ++a) {
        if (v[a].empty()) {
            b.min[a] = -1.0f;
            b.max[a] = 1.0f;
        } else {
            QuantileRange(v[a], &b.min[a], &b.max[a]);
        }
    }
    float largest = 0.0f;
    for (int a = 0; a < 3; ++a) largest = std::max(largest, b.max[a] - b.min[a]);
    if (!(largest > 1e-6f)) largest = 1.0f;  // A single point: a unit box around it.
    for (int a = 0; a < 3; ++a) {
        const float grow = std::max(kPad * largest, 0.5f * (kMinSide * largest - (b.max[a] - b.min[a])));
        b.min[a] -= grow;
        b.max[a] += grow;
    }
    return b;
}

Box ParticleBounds(const Simulation& sim, bool includeTracers) {
    const Vec3Span vp = sim.VortonPositions();
    const Vec3Span tp = includeTracers ? sim.TracerPositions() : Vec3Span{};
    std::vector<float> v[3];
    for (int a = 0; a < 3; ++a) {
        const Span<const float>& ca = a == 0 ? vp.x : a == 1 ? vp.y : vp.z;
        const Span<const float>& ta = a == 0 ? tp.x : a == 1 ? tp.y : tp.z;
        v[a].reserve(ca.size() + ta.size());
        for (float f : ca)
            if (std::isfinite(f)) v[a].push_back(f);
        for (float f : ta)
            if (std::isfinite(f)) v[a].push_back(f);
    }
    return RobustBounds(v);
}

void ViewBounds::Reset(const Box& initial) {
    mTarget = initial;
    mCurrent = initial;
}

void ViewBounds::Update(const Box& p) {
    for (int a = 0; a < 3; ++a) {
        mTarget.min[a] = std::min(mTarget.min[a], p.min[a]);
        mTarget.max[a] = std::max(mTarget.max[a], p.max[a]);
        mCurrent.min[a] += kEase * (mTarget.min[a] - mCurrent.min[a]);
        mCurrent.max[a] += kEase * (mTarget.max[a] - mCurrent.max[a]);
    }
}

render::FrameInput MakeFrameInput(const Simulation& sim, const Box& bounds) {
    render::FrameInput in;
    const Vec3Span vp = sim.VortonPositions();
    in.vortonCount = int(vp.size());
    in.vx = vp.x.data();
    in.vy = vp.y.data();
    in.vz = vp.z.data();
    const Vec3Span tp = sim.TracerPositions();
    in.tracerCount = int(tp.size());
    in.tx = tp.x.data();
    in.ty = tp.y.data();
    in.tz = tp.z.data();
    std::copy(bounds.min, bounds.min + 3, in.boundsMin);
    std::copy(bounds.max, bounds.max + 3, in.boundsMax);
    return in;
}

void StrongVortons(const Simulation& sim, std::vector<float>* x, std::vector<float>* y, std::vector<float>* z) {
    const Vec3Span p = sim.VortonPositions(), w = sim.VortonVorticity();
    std::vector<float> mag(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) mag[i] = Length(w[i]);
    if (mag.empty()) return;
    std::vector<float> sorted = mag;
    const std::size_t k = std::min(sorted.size() - 1, std::size_t(double(sorted.size()) * 0.995));
    std::nth_element(sorted.begin(), sorted.begin() + long(k), sorted.end());
    const float threshold = kStrongVorticity * sorted[k];
    for (std::size_t i = 0; i < mag.size(); ++i) {
        if (!(mag[i] >= threshold)) continue;
        x->push_back(p.x[i]);
        y->push_back(p.y[i]);
        z->push_back(p.z[i]);
    }
}

std::string FrameName(int index) {
    char b[32];
    std::snprintf(b, sizeof b, "frame_%05d.png", index);
    return b;
}

Status FrameDir::Prepare(const std::string& dir) {
    mDir = dir;
    mCreated.clear();
    mWritten = 0;
    auto fail = [&](const std::string& why) {
        for (auto it = mCreated.rbegin(); it != mCreated.rend(); ++it) {
            std::error_code ec;
            fs::remove(*it, ec);
        }
        mCreated.clear();
        return Status::Invalid("--frames " + dir + ": " + why);
    };
    // Create the missing ancestors one by one, remembering them so a failure can undo exactly that.
    const fs::path target = fs::path(dir).lexically_normal();
    fs::path partial;
    for (const fs::path& part : target) {
        partial /= part;
        std::error_code ec;
        const fs::file_status st = fs::status(partial, ec);
        if (fs::is_directory(st)) continue;
        if (fs::exists(st)) return fail(partial.string() + " exists and is not a directory");
        if (!fs::create_directory(partial, ec) || ec)
            return fail("cannot create directory " + partial.string() + (ec ? " (" + ec.message() + ")" : ""));
        mCreated.push_back(partial.string());
    }
    // Writability probe (access() would say yes to root even on a read-only mount).
    const std::string probe = File(".vorton-probe-" + std::to_string(long(getpid())));
    {
        std::ofstream f(probe, std::ios::binary);
        if (!f || !(f << "x") || !(f.flush())) {
            std::error_code ec;
            fs::remove(probe, ec);
            return fail("directory is not writable");
        }
    }
    std::error_code ec;
    fs::remove(probe, ec);
    return {};
}

void FrameDir::DiscardIfEmpty() {
    if (mWritten > 0) return;
    for (auto it = mCreated.rbegin(); it != mCreated.rend(); ++it) {
        std::error_code ec;
        fs::remove(*it, ec);  // Only removes empty directories.
    }
    mCreated.clear();
}

std::string FrameDir::File(const std::string& name) const { return (fs::path(mDir) / name).string(); }

Status FrameDir::WriteImage(const render::Image& image, const std::string& name) {
    const std::string final = File(name);
    const std::string tmp = File("." + name + ".tmp");
    std::string err;
    if (!render::WritePng(image, tmp, &err)) {
        std::error_code ec;
        fs::remove(tmp, ec);
        return {StatusCode::IoError, err};
    }
    std::error_code ec;
    fs::rename(tmp, final, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return {StatusCode::IoError, "cannot write " + final + ": " + ec.message()};
    }
    ++mWritten;
    return {};
}

std::unique_ptr<FrameRecorder> FrameRecorder::Create(const Config& config, Status* status) {
    std::string err;
    std::unique_ptr<render::GLContext> ctx = render::CreateOSMesaContext(config.width, config.height, &err);
    if (!ctx) {
        *status = {StatusCode::IoError, "cannot create the OSMesa rendering context: " + err};
        return nullptr;
    }
    std::unique_ptr<FrameRecorder> r(new FrameRecorder);
    r->mConfig = config;
    render::PathLineConfig paths;
    paths.vortonTracked = std::max(1, config.pathlines);
    paths.tracerTracked = std::max(1, config.pathlines);
    paths.length = std::max(2, config.pathLength);
    r->mRenderer = std::make_unique<render::SceneRenderer>(*ctx, paths);
    r->mContext = std::move(ctx);
    render::RenderOptions& o = r->mOptions;
    o.drawPathLines = config.pathlines > 0;
    o.textScale = config.width >= 560 ? 2 : 1;
    // Vortons show as their path lines (the newest end is where the vorton is); points on top of
    // them would hide the lines. Tracers as fine points so the cloud shows its structure.
    o.drawVortons = false;
    o.tracerPointSize = config.width * config.height >= 960 * 720 ? 2.0f : 1.0f;
    o.tracerAlpha = 0.8f;
    return r;
}

Status FrameRecorder::Begin(const Simulation& sim, FrameDir& dir) {
    mView.Reset(ParticleBounds(sim, true));
    mFrame = 0;
    mRenderer->ResetHistory();
    return RenderAndWrite(sim, 0, dir);
}

Status FrameRecorder::AfterStep(const Simulation& sim, int stepsDone, FrameDir& dir) {
    mView.Update(ParticleBounds(sim, true));
    if (stepsDone % mConfig.every != 0) {
        mRenderer->PushHistory(MakeFrameInput(sim, mView.Current()));
        return {};
    }
    return RenderAndWrite(sim, stepsDone, dir);
}

Status FrameRecorder::RenderAndWrite(const Simulation& sim, int stepsDone, FrameDir& dir) {
    render::FrameInput in = MakeFrameInput(sim, mView.Current());
    mRenderer->PushHistory(in);  // Path lines follow every vorton by index...
    for (auto& v : mStrong) v.clear();
    StrongVortons(sim, &mStrong[0], &mStrong[1], &mStrong[2]);  // ...points only the strong ones.
    in.vortonCount = int(mStrong[0].size());
    in.vx = mStrong[0].data();
    in.vy = mStrong[1].data();
    in.vz = mStrong[2].data();
    const render::Camera base = render::FrameBounds(in.boundsMin, in.boundsMax);
    const render::Camera cam = render::CameraForFrame(
        base, mConfig.orbit ? render::CameraMode::Orbit : render::CameraMode::Fixed, mFrame, kOrbitDegPerFrame);
    char text[160];
    std::snprintf(text, sizeof text, "%s  step %d/%d  t=%.2f s", mConfig.caption.c_str(), stepsDone,
                  mConfig.totalSteps, sim.Time());
    mOptions.overlayText = text;
    const render::Image img = mRenderer->Render(in, cam, mOptions);
    if (img.empty()) return {StatusCode::IoError, "rendering frame " + std::to_string(mFrame) + " failed: " +
                                                      mRenderer->LastError()};
    Status st = dir.WriteImage(img, FrameName(mFrame));
    if (!st.ok()) return st;
    ++mFrame;
    return {};
}

}  // namespace vorton::demo
