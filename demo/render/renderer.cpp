// SPDX-License-Identifier: MIT
// SceneRenderer: fixed-function GL (compatibility profile). Draw order matters for alpha blending
// without sorting: background, opaque bodies (writing depth), then translucent guides, path lines
// and points with depth test on but depth writes off, so translucent things never hide each other
// yet are still hidden behind bodies. Every piece of GL state we rely on is set at the start of each
// frame, so a frame's pixels do not depend on what was rendered before it.
#include "renderer.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "camera_math.h"

namespace vorton::render {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr int kSphereStacks = 32;
constexpr int kSphereSlices = 64;

// Clamp to [0, 1]; NaN maps to 0 so bad scalars cannot poison colours.
float Clamp01(float v) {
    return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
}
float Lerp(float a, float b, float t) {
    return a + (b - a) * t;
}

bool Finite3(float x, float y, float z) {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

// Fire palette, split into what the particle emits and what it scatters:
//   * emission: flame glows orange -> yellow-white with intensity, hot gas without flame glows dull
//     red, unburnt fuel a faint blue. Drawn additively, so dense flame saturates like real fire.
//   * smoke: grey, tinted warm by temperature, alpha-blended so it occludes what is behind it.
struct FireSample {
    float emit[3];
    float smoke[4];
};

FireSample SampleFire(const FrameInput& f, const RenderOptions& o, int i) {
    const float fl = f.flame ? Clamp01(f.flame[i] / o.flameMax) : 0.0f;
    const float sm = f.smoke ? Clamp01(f.smoke[i] / o.smokeMax) : 0.0f;
    const float fu = f.fuel ? Clamp01(f.fuel[i] / o.fuelMax) : 0.0f;
    const float tRange = o.temperatureMax - o.temperatureMin;
    const float te =
        f.temperature && tRange != 0.0f ? Clamp01((f.temperature[i] - o.temperatureMin) / tRange) : 0.0f;
    const float flameLo[3] = {0.9f, 0.22f, 0.03f}, flameHi[3] = {1.0f, 0.68f, 0.18f};
    const float hot[3] = {0.8f, 0.16f, 0.05f}, fuelCol[3] = {0.2f, 0.3f, 0.9f};
    const float grey[3] = {0.5f, 0.5f, 0.53f}, warmGrey[3] = {0.62f, 0.36f, 0.26f};
    FireSample out{};
    for (int c = 0; c < 3; ++c) {
        out.emit[c] = o.fireGlow * (fl * Lerp(flameLo[c], flameHi[c], fl) +
                                    0.35f * (1.0f - fl) * te * hot[c] + 0.3f * fu * fuelCol[c]);
        out.smoke[c] = Lerp(grey[c], warmGrey[c], 0.6f * te);
    }
    out.smoke[3] = o.tracerAlpha * Clamp01(0.06f + 0.8f * std::max(sm, 0.4f * te));
    return out;
}

// One colour summarising a tracer (used for its path line): emission over smoke.
void FireColour(const FrameInput& f, const RenderOptions& o, int i, float out[4]) {
    const FireSample s = SampleFire(f, o, i);
    const float e = Clamp01(std::max(s.emit[0], std::max(s.emit[1], s.emit[2])));
    for (int c = 0; c < 3; ++c) out[c] = Clamp01(s.emit[c] + (1.0f - e) * s.smoke[c]);
    out[3] = std::max(e, s.smoke[3]);
}

}  // namespace

// Camera-derived data shared by the draw passes of one frame.
struct SceneRenderer::View {
    float eye[3];
    float forward[3];   // Unit view direction.
    float center[3];    // Bounds centre.
    float radius;       // Bounds radius (half diagonal), > 0.
    float centerDepth;  // Distance from eye to bounds centre along forward.
};

SceneRenderer::SceneRenderer(GLContext& ctx, const PathLineConfig& paths)
    : ctx_(ctx),
      vortonPaths_(paths.vortonTracked, paths.length),
      tracerPaths_(paths.tracerTracked, paths.length) {
    // Unit UV sphere; for a unit sphere the vertex position is also its normal.
    for (int st = 0; st <= kSphereStacks; ++st) {
        const float phi = kPi * static_cast<float>(st) / kSphereStacks;
        for (int sl = 0; sl <= kSphereSlices; ++sl) {
            const float theta = 2.0f * kPi * static_cast<float>(sl) / kSphereSlices;
            sphereVerts_.push_back(std::sin(phi) * std::cos(theta));
            sphereVerts_.push_back(std::sin(phi) * std::sin(theta));
            sphereVerts_.push_back(std::cos(phi));
        }
    }
    const unsigned int row = kSphereSlices + 1;
    for (unsigned int st = 0; st < static_cast<unsigned int>(kSphereStacks); ++st) {
        for (unsigned int sl = 0; sl < static_cast<unsigned int>(kSphereSlices); ++sl) {
            const unsigned int a = st * row + sl, b = a + row;
            // Counter-clockwise seen from outside.
            sphereIndices_.insert(sphereIndices_.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
}

void SceneRenderer::PushHistory(const FrameInput& f) {
    vortonPaths_.Push(f.vortonCount, f.vx, f.vy, f.vz);
    tracerPaths_.Push(f.tracerCount, f.tx, f.ty, f.tz);
}

void SceneRenderer::ResetHistory() {
    vortonPaths_.Reset();
    tracerPaths_.Reset();
}

Image SceneRenderer::PushAndRender(const FrameInput& f, const Camera& camera, const RenderOptions& o) {
    PushHistory(f);
    return Render(f, camera, o);
}

Image SceneRenderer::Render(const FrameInput& f, const Camera& camera, const RenderOptions& o) {
    lastError_.clear();
    if (!ctx_.MakeCurrent()) {
        lastError_ = std::string("SceneRenderer::Render: MakeCurrent failed (") + ctx_.BackendName() + ")";
        return Image{};
    }
    const int w = ctx_.Width(), h = ctx_.Height();
    // Drop errors left by other code so ours are attributable (bounded: some drivers keep returning
    // an error when something is badly wrong, and we must not spin forever).
    for (int i = 0; i < 64 && glGetError() != GL_NO_ERROR; ++i) {
    }

    // --- Derived view ------------------------------------------------------------------------------
    const detail::Basis basis = detail::MakeBasis(o.upAxis);
    View v{};
    float half[3];
    bool boundsOk = true;
    for (int i = 0; i < 3; ++i) {
        boundsOk = boundsOk && std::isfinite(f.boundsMin[i]) && std::isfinite(f.boundsMax[i]) &&
                   f.boundsMin[i] <= f.boundsMax[i];
    }
    for (int i = 0; i < 3; ++i) {
        v.center[i] = boundsOk ? 0.5f * (f.boundsMin[i] + f.boundsMax[i]) : camera.target[i];
        half[i] = boundsOk ? 0.5f * (f.boundsMax[i] - f.boundsMin[i]) : 0.5f * camera.distance;
    }
    v.radius = std::max(detail::Length3(half), 1e-3f);
    detail::EyePosition(camera, basis, v.eye);
    float toTarget[3] = {camera.target[0] - v.eye[0], camera.target[1] - v.eye[1],
                         camera.target[2] - v.eye[2]};
    const float tlen = std::max(detail::Length3(toTarget), 1e-20f);
    for (float& c : toTarget) c /= tlen;
    std::copy(toTarget, toTarget + 3, v.forward);
    const float toCenter[3] = {v.center[0] - v.eye[0], v.center[1] - v.eye[1], v.center[2] - v.eye[2]};
    v.centerDepth = detail::Dot3(toCenter, v.forward);
    // Clip planes hug the bounds sphere (with slack for bodies poking out) to keep depth precision.
    const float zFar = std::max(v.centerDepth + 2.0f * v.radius, 1e-2f);
    const float zNear = std::max(v.centerDepth - 2.0f * v.radius, zFar * 1e-3f);

    // --- Baseline state (explicit every frame for determinism) -------------------------------------
    glViewport(0, 0, w, h);
    glDisable(GL_LIGHTING);
    glDisable(GL_FOG);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_TEXTURE_2D);
    glDisable(GL_POINT_SMOOTH);
    glDisable(GL_LINE_SMOOTH);
    glDisable(GL_DITHER);  // Dithering would add position-dependent noise to gradients.
    glDisable(GL_COLOR_MATERIAL);
    glDisable(GL_NORMALIZE);
    glShadeModel(GL_SMOOTH);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearColor(o.backgroundBottom[0], o.backgroundBottom[1], o.backgroundBottom[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

    DrawBackground(o);
    // The clear and the background leave alpha = 1; freeze it so the PNG stays opaque however the
    // translucent passes blend (GL 1.0 has no separate alpha blend function).
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);

    float m[16];
    glMatrixMode(GL_PROJECTION);
    detail::Perspective(camera.fovYDeg, static_cast<float>(w) / static_cast<float>(h), zNear, zFar, m);
    glLoadMatrixf(m);
    glMatrixMode(GL_MODELVIEW);
    detail::LookAt(v.eye, camera.target, basis.up, m);
    glLoadMatrixf(m);

    if (o.fog) {
        // Fog towards the colour in the middle of the gradient, where most of the scene sits.
        const float fogCol[4] = {0.5f * (o.backgroundTop[0] + o.backgroundBottom[0]),
                                 0.5f * (o.backgroundTop[1] + o.backgroundBottom[1]),
                                 0.5f * (o.backgroundTop[2] + o.backgroundBottom[2]), 1.0f};
        glEnable(GL_FOG);
        glFogi(GL_FOG_MODE, GL_LINEAR);
        glFogfv(GL_FOG_COLOR, fogCol);
        glFogf(GL_FOG_START, v.centerDepth + o.fogStart * v.radius);
        glFogf(GL_FOG_END, v.centerDepth + o.fogEnd * v.radius);
        glHint(GL_FOG_HINT, GL_NICEST);
    }
    glEnable(GL_DEPTH_TEST);

    if (o.drawBodies) DrawBodies(f, o);
    DrawGuides(f, o);
    if (o.drawPathLines) {
        if (o.drawTracerPaths) {
            // With the fire palette each tracer's line takes that tracer's current colour, so flame
            // and smoke streaks read differently; otherwise one colour for all.
            const bool fire = f.smoke || f.flame || f.fuel || f.temperature;
            std::vector<float> slotRgb;
            if (fire && f.tracerCount > 0) {
                slotRgb.resize(static_cast<size_t>(tracerPaths_.Slots()) * 3u);
                for (int s = 0; s < tracerPaths_.Slots(); ++s) {
                    const int idx = tracerPaths_.ParticleIndex(s);
                    float c[4] = {o.tracerPathColor[0], o.tracerPathColor[1], o.tracerPathColor[2], 1.0f};
                    if (idx < f.tracerCount) FireColour(f, o, idx, c);
                    std::copy(c, c + 3, &slotRgb[static_cast<size_t>(s) * 3u]);
                }
            }
            DrawPaths(tracerPaths_, o.tracerPathColor, slotRgb.empty() ? nullptr : slotRgb.data(), o, v);
        }
        if (o.drawVortonPaths) DrawPaths(vortonPaths_, o.vortonPathColor, nullptr, o, v);
    }
    if (o.drawTracers) DrawTracers(f, o, v);
    if (o.drawVortons) DrawVortons(f, o);

    const GLenum glErr = glGetError();
    Image img;
    std::string readErr;
    if (!ctx_.ReadPixels(&img, &readErr)) {
        lastError_ = "SceneRenderer::Render: " + readErr;
        return Image{};
    }
    if (glErr != GL_NO_ERROR) {
        // Still return the picture: a stray GL error usually means one pass is missing, not garbage.
        lastError_ = "SceneRenderer::Render: GL error " + std::to_string(glErr) + " during drawing";
    }
    if (!o.overlayText.empty()) {
        const int s = std::max(1, o.textScale);
        DrawTextShadowed(img, 4 * s, 4 * s, o.overlayText, o.textColour, s);
    }
    return img;
}

void SceneRenderer::DrawPaths(const PathLines& paths, const float rgb[3], const float* slotRgb,
                              const RenderOptions& o, const View& v) {
    const int n = paths.Size();
    if (n < 2) return;
    const float maxStep = o.maxPathStep > 0.0f ? o.maxPathStep * 2.0f * v.radius : 0.0f;
    const float cap = static_cast<float>(paths.Capacity() - 1);
    scratchPos_.clear();
    scratchCol_.clear();
    std::vector<std::pair<int, int>> strips;  // (first vertex, count)
    for (int s = 0; s < paths.Slots(); ++s) {
        const float* col = slotRgb ? slotRgb + static_cast<size_t>(s) * 3u : rgb;
        int start = static_cast<int>(scratchPos_.size() / 3);
        float prev[3] = {0, 0, 0};
        bool havePrev = false;
        auto flush = [&]() {
            const int end = static_cast<int>(scratchPos_.size() / 3);
            if (end - start >= 2)
                strips.emplace_back(start, end - start);
            else if (end - start == 1) {  // A lone vertex draws nothing; drop it.
                scratchPos_.resize(scratchPos_.size() - 3);
                scratchCol_.resize(scratchCol_.size() - 4);
            }
            start = static_cast<int>(scratchPos_.size() / 3);
        };
        // Oldest to newest so the strip runs forward in time.
        for (int age = n - 1; age >= 0; --age) {
            float p[3];
            if (!paths.Sample(s, age, p)) {
                flush();
                havePrev = false;
                continue;
            }
            if (havePrev && maxStep > 0.0f) {
                const float d[3] = {p[0] - prev[0], p[1] - prev[1], p[2] - prev[2]};
                if (detail::Length3(d) > maxStep) flush();
            }
            // Fade: alpha falls off with age (quadratically, so the head is crisp and the tail wispy);
            // colour also dims a little so old segments recede even where many lines overlap.
            const float t = 1.0f - static_cast<float>(age) / cap;
            const float bright = 0.55f + 0.45f * t;
            scratchPos_.insert(scratchPos_.end(), {p[0], p[1], p[2]});
            scratchCol_.insert(scratchCol_.end(),
                               {col[0] * bright, col[1] * bright, col[2] * bright, o.pathLineAlpha * t * t});
            std::copy(p, p + 3, prev);
            havePrev = true;
        }
        flush();
    }
    if (strips.empty()) return;
    glEnable(GL_BLEND);
    glDepthMask(GL_FALSE);
    glLineWidth(std::max(1.0f, o.pathLineWidth));
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, scratchPos_.data());
    glColorPointer(4, GL_FLOAT, 0, scratchCol_.data());
    for (const auto& st : strips) glDrawArrays(GL_LINE_STRIP, st.first, st.second);
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glLineWidth(1.0f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

void SceneRenderer::DrawTracers(const FrameInput& f, const RenderOptions& o, const View& v) {
    if (f.tracerCount <= 0 || !f.tx || !f.ty || !f.tz) return;
    const bool fire = f.smoke || f.flame || f.fuel || f.temperature;
    scratchPos_.clear();
    scratchCol_.clear();
    scratchPos_.reserve(static_cast<size_t>(f.tracerCount) * 3u);
    scratchCol_.reserve(static_cast<size_t>(f.tracerCount) * 4u);
    // Fire mode: emissive tracers go to a second list drawn additively after the smoke.
    std::vector<float> glowPos, glowCol;
    const float nearCol[3] = {0.88f, 0.94f, 1.0f}, farCol[3] = {0.22f, 0.4f, 0.85f};
    for (int i = 0; i < f.tracerCount; ++i) {
        const float x = f.tx[i], y = f.ty[i], z = f.tz[i];
        if (!Finite3(x, y, z)) continue;
        if (fire) {
            const FireSample fs = SampleFire(f, o, i);
            scratchPos_.insert(scratchPos_.end(), {x, y, z});
            scratchCol_.insert(scratchCol_.end(), {fs.smoke[0], fs.smoke[1], fs.smoke[2], fs.smoke[3]});
            if (std::max(fs.emit[0], std::max(fs.emit[1], fs.emit[2])) > 1.0f / 255.0f) {
                glowPos.insert(glowPos.end(), {x, y, z});
                glowCol.insert(glowCol.end(), {fs.emit[0], fs.emit[1], fs.emit[2], 1.0f});
            }
            continue;
        }
        // Blue-white near, deep blue far: a colour depth cue on top of fog.
        const float d[3] = {x - v.eye[0], y - v.eye[1], z - v.eye[2]};
        const float depth = detail::Dot3(d, v.forward);
        const float t = Clamp01((depth - (v.centerDepth - v.radius)) / (2.0f * v.radius));
        scratchPos_.insert(scratchPos_.end(), {x, y, z});
        scratchCol_.insert(scratchCol_.end(), {Lerp(nearCol[0], farCol[0], t), Lerp(nearCol[1], farCol[1], t),
                                               Lerp(nearCol[2], farCol[2], t), o.tracerAlpha});
    }
    glEnable(GL_BLEND);
    glDepthMask(GL_FALSE);
    glPointSize(std::max(1.0f, o.tracerPointSize));
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    if (!scratchPos_.empty()) {
        glVertexPointer(3, GL_FLOAT, 0, scratchPos_.data());
        glColorPointer(4, GL_FLOAT, 0, scratchCol_.data());
        glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(scratchPos_.size() / 3));
    }
    if (!glowPos.empty()) {
        // Additive light is order independent. Fog must fade it to black (less light), not add the
        // fog colour, so swap the fog colour for this pass.
        float fogCol[4];
        glGetFloatv(GL_FOG_COLOR, fogCol);
        const float black[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        glFogfv(GL_FOG_COLOR, black);
        glBlendFunc(GL_ONE, GL_ONE);
        glVertexPointer(3, GL_FLOAT, 0, glowPos.data());
        glColorPointer(4, GL_FLOAT, 0, glowCol.data());
        glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(glowPos.size() / 3));
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glFogfv(GL_FOG_COLOR, fogCol);
    }
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glPointSize(1.0f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

void SceneRenderer::DrawVortons(const FrameInput& f, const RenderOptions& o) {
    if (f.vortonCount <= 0 || !f.vx || !f.vy || !f.vz) return;
    scratchPos_.clear();
    scratchPos_.reserve(static_cast<size_t>(f.vortonCount) * 3u);
    for (int i = 0; i < f.vortonCount; ++i) {
        if (Finite3(f.vx[i], f.vy[i], f.vz[i]))
            scratchPos_.insert(scratchPos_.end(), {f.vx[i], f.vy[i], f.vz[i]});
    }
    if (scratchPos_.empty()) return;
    glEnable(GL_BLEND);
    glDepthMask(GL_FALSE);
    glPointSize(std::max(1.0f, o.vortonPointSize));
    glColor4fv(o.vortonColor);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, scratchPos_.data());
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(scratchPos_.size() / 3));
    glDisableClientState(GL_VERTEX_ARRAY);
    glPointSize(1.0f);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

}  // namespace vorton::render
