// SPDX-License-Identifier: MIT
#include "frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "video.h"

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

// Nearest particle to a point, for the path slots after a remesh: the particles binned in a grid of cubic
// cells (at most kNearestDims per axis, about one particle per cell), searched in growing shells of cells
// around the point until no unvisited cell can hold a closer particle. The answer is that of a scan of all
// particles: the smallest distance, the first index among equal ones (non-finite positions never match).
class NearestParticle {
public:
    explicit NearestParticle(const Vec3Span& pos) : mPos(pos) {
        const std::size_t n = pos.size();
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        std::size_t finite = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const float q[3] = {pos.x[j], pos.y[j], pos.z[j]};
            if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))) continue;
            ++finite;
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], q[a]);
                hi[a] = std::max(hi[a], q[a]);
            }
        }
        if (finite == 0) return;
        const double ext = std::max({double(hi[0]) - lo[0], double(hi[1]) - lo[1], double(hi[2]) - lo[2], 1e-30});
        double volume = 1.0;
        for (int a = 0; a < 3; ++a) volume *= std::max(double(hi[a]) - lo[a], ext * 1e-3);
        mCell = std::max(std::cbrt(volume / double(finite)), ext / kNearestDims);
        std::size_t cells = 1;
        for (int a = 0; a < 3; ++a) {
            mLo[a] = lo[a];
            mDims[a] = std::min(kNearestDims, int((double(hi[a]) - lo[a]) / mCell) + 1);
            cells *= std::size_t(mDims[a]);
        }
        mStart.assign(cells + 1, 0);
        std::vector<std::size_t> cellOf(n, cells);
        for (std::size_t j = 0; j < n; ++j) {
            const float q[3] = {pos.x[j], pos.y[j], pos.z[j]};
            if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))) continue;
            int c[3];
            for (int a = 0; a < 3; ++a) c[a] = Coord(q[a], a);
            cellOf[j] = Flat(c);
            ++mStart[cellOf[j] + 1];
        }
        for (std::size_t c = 0; c < cells; ++c) mStart[c + 1] += mStart[c];
        mItems.resize(mStart[cells]);
        std::vector<std::size_t> fill(mStart.begin(), mStart.end() - 1);
        for (std::size_t j = 0; j < n; ++j)
            if (cellOf[j] < cells) mItems[fill[cellOf[j]]++] = int(j);
    }

    /// Index of the nearest particle to p, -1 if none (p or every particle non-finite).
    int Find(const float p[3]) const {
        if (mItems.empty() || !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) return -1;
        int c[3];
        for (int a = 0; a < 3; ++a) c[a] = Coord(p[a], a);
        const int maxShell = std::max({mDims[0], mDims[1], mDims[2]});
        int best = -1;
        float bestD = INFINITY;
        for (int r = 0; r <= maxShell; ++r) {
            for (int k = c[2] - r; k <= c[2] + r; ++k)
                for (int j = c[1] - r; j <= c[1] + r; ++j)
                    for (int i = c[0] - r; i <= c[0] + r; ++i) {
                        // Only the shell's surface: the inside was searched at smaller r.
                        if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
                        if (i < 0 || j < 0 || k < 0 || i >= mDims[0] || j >= mDims[1] || k >= mDims[2]) continue;
                        const int cc[3] = {i, j, k};
                        const std::size_t f = Flat(cc);
                        for (std::size_t t = mStart[f]; t < mStart[f + 1]; ++t) {
                            const int q = mItems[t];
                            const float dx = mPos.x[std::size_t(q)] - p[0], dy = mPos.y[std::size_t(q)] - p[1],
                                        dz = mPos.z[std::size_t(q)] - p[2];
                            const float d = dx * dx + dy * dy + dz * dz;
                            if (d < bestD || (d == bestD && q < best)) best = q, bestD = d;
                        }
                    }
            // A particle outside shell r is at least r cells away along some axis (a point outside the
            // grid is clamped onto its border, which only brings it closer): done when the best is nearer,
            // with a margin over the rounding of the float distances.
            const double bound = double(r) * mCell;
            if (best >= 0 && double(bestD) < bound * bound * (1.0 - 1e-4)) break;
        }
        return best;
    }

private:
    static constexpr int kNearestDims = 64;
    int Coord(float v, int a) const {
        const double t = std::floor((double(v) - mLo[a]) / mCell);
        return t < 0.0 ? 0 : t >= double(mDims[a]) ? mDims[a] - 1 : int(t);
    }
    std::size_t Flat(const int c[3]) const {
        return (std::size_t(c[2]) * std::size_t(mDims[1]) + std::size_t(c[1])) * std::size_t(mDims[0]) + std::size_t(c[0]);
    }
    Vec3Span mPos;
    double mLo[3] = {0, 0, 0}, mCell = 1.0;
    int mDims[3] = {1, 1, 1};
    std::vector<std::size_t> mStart;
    std::vector<int> mItems;
};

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

Box ParticleBounds(const Simulation& sim, bool includeTracers, bool includeBodies) {
    const Vec3Span vp = sim.VortonPositions();
    const Vec3Span tp = includeTracers ? sim.TracerPositions() : Vec3Span{};
    const Span<const BodyInfo> bodies = includeBodies ? sim.Bodies() : Span<const BodyInfo>{};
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
    if (v[0].empty() && v[1].empty() && v[2].empty() && bodies.empty()) {
        Box b;
        b.empty = true;
        return b;
    }
    Box box = RobustBounds(v);
    // Bodies are always in view (a few points would not move a quantile): their bounding spheres.
    for (const BodyInfo& b : bodies) {
        const BodyDesc& d = b.desc;
        const float r = d.shape == BodyShape::Sphere ? d.radius : Length(d.halfExtents);
        const float c[3] = {d.position.x, d.position.y, d.position.z};
        for (int a = 0; a < 3; ++a) {
            if (!std::isfinite(c[a]) || !std::isfinite(r)) continue;
            if (v[a].empty()) {  // Only bodies so far.
                box.min[a] = c[a] - r;
                box.max[a] = c[a] + r;
            }
            box.min[a] = std::min(box.min[a], c[a] - 1.5f * r);
            box.max[a] = std::max(box.max[a], c[a] + 1.5f * r);
        }
    }
    return box;
}

void ViewBounds::Reset(const Box& initial) {
    mTarget = initial;
    mCurrent = initial;
}

void ViewBounds::Update(const Box& p) {
    if (p.empty) return;
    if (mCurrent.empty) {  // Emitter scenes start empty: frame what appears first.
        Reset(p);
        return;
    }
    for (int a = 0; a < 3; ++a) {
        mTarget.min[a] = std::min(mTarget.min[a], p.min[a]);
        mTarget.max[a] = std::max(mTarget.max[a], p.max[a]);
        mCurrent.min[a] += kEase * (mTarget.min[a] - mCurrent.min[a]);
        mCurrent.max[a] += kEase * (mTarget.max[a] - mCurrent.max[a]);
    }
}

void PathSubset::Update(const Vec3Span& pos, const Span<const float>& ages, double time, bool replaced) {
    const int n = int(pos.size());
    const int slots = int(mSlot.size());
    mFresh.assign(mSlot.size(), 0);
    std::vector<int> map;  // Previous index -> index now, -1 = died.
    const int prevN = int(mPrevPos[0].size());
    int survivors = 0;     // Particles now that existed before; the rest are newborns.
    const bool first = !mStarted;
    const bool haveAges =
        ages.size() == pos.size() && n > 0 && (first || mPrevAge.size() == mPrevPos[0].size());
    mStarted = true;
    if (first) {
    } else if (replaced) {
        // A remesh replaced the population: the vorticity a slot's particle carried is now on the lattice
        // nodes around it, so the slot follows the nearest new particle (the first of equal distances).
        const NearestParticle nearest(pos);
        for (int& idx : mSlot) {
            if (idx < 0 || idx >= prevN) {
                idx = -1;
                continue;
            }
            const float p[3] = {mPrevPos[0][std::size_t(idx)], mPrevPos[1][std::size_t(idx)], mPrevPos[2][std::size_t(idx)]};
            idx = nearest.Find(p);
        }
        survivors = n;
    } else if (!haveAges) {
        // No ages, no emitter: nothing dies and indices are stable. A smaller set means someone removed
        // particles: start over. A larger set appends newborns.
        if (n >= prevN) {
            map.resize(std::size_t(prevN));
            for (int i = 0; i < prevN; ++i) map[std::size_t(i)] = i;
            survivors = prevN;
        } else {
            std::fill(mSlot.begin(), mSlot.end(), -1);
        }
    } else {
        // Align: survivors keep their order and are one step older (ages grow by the step), so walk both
        // lists; an old particle with no partner here died. Within a batch of equal age the position
        // decides (a survivor moved by one step, a dead neighbour was elsewhere); when no position in the
        // batch fits (a body pushed the particle) the first of equal age is taken.
        const float dt = float(time - mPrevTime);
        const float ageTol = 0.25f * std::max(dt, 1e-6f);
        auto sameAge = [&](int i, int j) { return std::fabs(ages[std::size_t(j)] - (mPrevAge[std::size_t(i)] + dt)) <= ageTol; };
        auto moved2 = [&](int i, int j) {
            float d2 = 0.0f;
            const float now[3] = {pos.x[std::size_t(j)], pos.y[std::size_t(j)], pos.z[std::size_t(j)]};
            for (int a = 0; a < 3; ++a) {
                const float d = now[a] - mPrevPos[a][std::size_t(i)];
                d2 += d * d;
            }
            return d2;
        };
        map.assign(std::size_t(prevN), -1);
        int j = 0;
        for (int i = 0; i < prevN && j < n;) {
            if (!sameAge(i, j)) {
                ++i;  // i died (j is younger: a later survivor or a newborn).
                continue;
            }
            // Among the run i..k of the same age as j, the closest previous position is j's particle
            // (usually i itself: it is closer than its neighbour, and the scan stops there).
            int best = i;
            float bestD = moved2(i, j);
            if (i + 1 < prevN && sameAge(i + 1, j) && moved2(i + 1, j) < bestD) {
                for (int k = i + 1; k < prevN && sameAge(k, j) && k < i + 64; ++k) {
                    const float d = moved2(k, j);
                    if (d < bestD) best = k, bestD = d;
                }
            }
            map[std::size_t(best)] = j;  // i..best-1 died.
            i = best + 1;
            ++j;
        }
        survivors = j;
    }
    if (!replaced || first)
        for (int& idx : mSlot) idx = idx >= 0 && idx < int(map.size()) ? map[std::size_t(idx)] : -1;
    // Refill free slots from the newborns (all particles at the start), spread evenly over them.
    const int newborn = n - survivors;
    int freeSlots = 0;
    for (int idx : mSlot) freeSlots += idx < 0;
    // At the start every slot is filled (stride over all particles); later, with emitters, a few per step.
    const int budget = first || !haveAges ? slots : std::max(1, slots / 32);
    const int take = std::min({freeSlots, newborn, budget});
    if (take > 0) {
        // Slot order follows particle order, so the stride pattern of a plain scene is s * stride.
        const double stride = double(newborn) / double(take);
        int t = 0;
        for (int s = 0; s < slots && t < take; ++s) {
            if (mSlot[std::size_t(s)] >= 0) continue;
            mSlot[std::size_t(s)] = survivors + int(double(t) * stride);
            mFresh[std::size_t(s)] = !first;  // Absent for a frame: a line never joins two particles.
            ++t;
        }
    }
    for (int a = 0; a < 3; ++a) mXyz[a].assign(mSlot.size(), std::nanf(""));
    for (int s = 0; s < slots; ++s) {
        const int idx = Index(s);
        if (idx < 0) continue;
        mXyz[0][std::size_t(s)] = pos.x[std::size_t(idx)];
        mXyz[1][std::size_t(s)] = pos.y[std::size_t(idx)];
        mXyz[2][std::size_t(s)] = pos.z[std::size_t(idx)];
    }
    mPrevAge.assign(ages.begin(), ages.end());
    mPrevPos[0].assign(pos.x.begin(), pos.x.end());
    mPrevPos[1].assign(pos.y.begin(), pos.y.end());
    mPrevPos[2].assign(pos.z.begin(), pos.z.end());
    mPrevTime = time;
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
    // Tracer scalars exist only with heat / combustion; an empty span leaves the pointer null.
    const TracerScalarSpans ts = sim.TracerScalars();
    auto scalar = [&](const Span<const float>& sp) { return sp.size() == tp.size() && !sp.empty() ? sp.data() : nullptr; };
    in.temperature = scalar(ts.temperature);
    in.fuel = scalar(ts.fuel);
    in.flame = scalar(ts.flame);
    in.smoke = scalar(ts.smoke);
    for (const BodyInfo& b : sim.Bodies()) {
        const BodyDesc& d = b.desc;
        render::Body rb;
        rb.shape = d.shape == BodyShape::Sphere ? render::kBodySphere : render::kBodyBox;
        rb.center[0] = d.position.x;
        rb.center[1] = d.position.y;
        rb.center[2] = d.position.z;
        rb.radius = d.radius;
        rb.halfExtents[0] = d.halfExtents.x;
        rb.halfExtents[1] = d.halfExtents.y;
        rb.halfExtents[2] = d.halfExtents.z;
        rb.orientation[0] = d.orientation.w;
        rb.orientation[1] = d.orientation.x;
        rb.orientation[2] = d.orientation.y;
        rb.orientation[3] = d.orientation.z;
        in.bodies.push_back(rb);
    }
    std::copy(bounds.min, bounds.min + 3, in.boundsMin);
    std::copy(bounds.max, bounds.max + 3, in.boundsMax);
    return in;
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
    const int slots = std::max(1, config.pathlines);
    std::unique_ptr<FrameRecorder> r(new FrameRecorder(slots));
    r->mConfig = config;
    render::PathLineConfig paths;
    paths.vortonTracked = slots;  // The renderer's stride is then 1: PathSubset picks the particles.
    paths.tracerTracked = slots;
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
    // Fire palette: temperature from ambient (no glow) to ambient + kHotRange (full glow).
    constexpr float kHotRange = 900.0f;
    o.temperatureMin = config.ambientTemperature;
    o.temperatureMax = config.ambientTemperature + kHotRange;
    // Unburnt fuel glows faintly blue; at full weight it turns the base of a flame pink.
    o.fuelMax = 3.0f;
    return r;
}

Status FrameRecorder::Begin(const Simulation& sim, const FrameSinks& out) {
    // Dense tracer clouds saturate at full alpha and lose their structure: fade points as the count
    // grows beyond ~1 per 40 pixels (8000 tracers in 640x480 keep 0.8).
    const double perPixel = double(sim.TracerCount()) / (double(mConfig.width) * mConfig.height);
    mOptions.tracerAlpha = float(std::clamp(0.8 * std::sqrt(0.026 / std::max(perPixel, 1e-9)), 0.35, 0.8));
    mView.Reset(ParticleBounds(sim, true, true));
    mFrame = 0;
    mRenderer->ResetHistory();
    Track(sim);
    return RenderAndWrite(sim, 0, out);
}

Status FrameRecorder::AfterStep(const Simulation& sim, int stepsDone, const FrameSinks& out, bool remeshed) {
    mView.Update(ParticleBounds(sim, true, false));
    Track(sim, remeshed);  // Path lines sample every step, frames are rendered every `every` steps.
    if (stepsDone % mConfig.every != 0) return {};
    return RenderAndWrite(sim, stepsDone, out);
}

void FrameRecorder::Track(const Simulation& sim, bool remeshed) {
    mVortonSlots.Update(sim.VortonPositions(), sim.VortonAges(), sim.Time(), remeshed);
    mTracerSlots.Update(sim.TracerPositions(), sim.TracerAges(), sim.Time());
    render::FrameInput h;
    h.vortonCount = mVortonSlots.Slots();
    h.vx = mVortonSlots.X().data();
    h.vy = mVortonSlots.Y().data();
    h.vz = mVortonSlots.Z().data();
    h.tracerCount = mTracerSlots.Slots();
    h.tx = mTracerSlots.X().data();
    h.ty = mTracerSlots.Y().data();
    h.tz = mTracerSlots.Z().data();
    mRenderer->PushHistory(h);
}

void FrameRecorder::PermuteTracers(render::FrameInput* in) {
    // The renderer colours tracer path line s like tracer s of the frame, so with the fire palette the
    // tracked tracers go first, in slot order (NaN, i.e. not drawn, for an empty slot), then the rest.
    const float* src[7] = {in->tx, in->ty, in->tz, in->smoke, in->flame, in->fuel, in->temperature};
    const int n = in->tracerCount, slots = mTracerSlots.Slots();
    std::vector<std::uint8_t> tracked(std::size_t(std::max(0, n)), 0);
    for (auto& v : mPerm) v.clear();
    for (int s = 0; s < slots; ++s) {
        const int idx = mTracerSlots.Index(s);
        if (idx >= 0 && idx < n) tracked[std::size_t(idx)] = 1;
        for (int c = 0; c < 7; ++c)
            if (src[c]) mPerm[c].push_back(idx >= 0 && idx < n ? src[c][idx] : (c < 3 ? std::nanf("") : 0.0f));
    }
    for (int i = 0; i < n; ++i)
        if (!tracked[std::size_t(i)])
            for (int c = 0; c < 7; ++c)
                if (src[c]) mPerm[c].push_back(src[c][i]);
    const float** dst[7] = {&in->tx, &in->ty, &in->tz, &in->smoke, &in->flame, &in->fuel, &in->temperature};
    for (int c = 0; c < 7; ++c)
        if (src[c]) *dst[c] = mPerm[c].data();
    in->tracerCount = int(mPerm[0].size());
}

Status FrameRecorder::RenderAndWrite(const Simulation& sim, int stepsDone, const FrameSinks& out) {
    render::FrameInput in = MakeFrameInput(sim, mView.Current());
    if (in.smoke || in.flame || in.fuel || in.temperature) PermuteTracers(&in);
    const render::Camera base = render::FrameBounds(in.boundsMin, in.boundsMax);
    const render::Camera cam = render::CameraForFrame(
        base, mConfig.orbit ? render::CameraMode::Orbit : render::CameraMode::Fixed, mFrame, kOrbitDegPerFrame);
    char text[160];
    std::snprintf(text, sizeof text, "step %d/%d  t=%.2f s", stepsDone, mConfig.totalSteps, sim.Time());
    // Caption and step on one line if they fit the frame's width, else on two, else the step alone.
    const int room = mConfig.width - 8 * mOptions.textScale;
    auto fits = [&](const std::string& t) { return render::TextWidth(t, mOptions.textScale) <= room; };
    const std::string one = mConfig.caption + "  " + text;
    mOptions.overlayText = fits(one) ? one : fits(mConfig.caption) ? mConfig.caption + "\n" + text : std::string(text);
    const render::Image img = mRenderer->Render(in, cam, mOptions);
    if (img.empty()) return {StatusCode::IoError, "rendering frame " + std::to_string(mFrame) + " failed: " +
                                                      mRenderer->LastError()};
    Status st;
    if (out.dir && !(st = out.dir->WriteImage(img, FrameName(mFrame))).ok()) return st;
    if (out.video && !(st = out.video->Write(img)).ok()) return st;
    ++mFrame;
    return {};
}

}  // namespace vorton::demo
