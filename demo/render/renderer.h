// SPDX-License-Identifier: MIT
// Fixed-function OpenGL scene renderer for the Vorton demo: vortons and passive tracers as points,
// fading path lines, shaded rigid bodies, fog as a depth cue, bounds/ground/axes for orientation.
//
// The renderer knows nothing about the simulation library: it takes plain SoA float arrays. It is
// deterministic (no clocks, no randomness, every GL state set explicitly each frame), so the same
// inputs and history give the same pixels on the same machine/driver.
#pragma once

#include <string>
#include <vector>

#include "gl_context.h"
#include "image.h"
#include "path_lines.h"

namespace vorton::render {

/// Orbit camera. Angles in degrees. yaw turns about the up axis (RenderOptions::upAxis), pitch is
/// the elevation above the ground plane (clamped to +-89), distance is eye-to-target. With z up,
/// yaw 0 puts the eye on the +x side and yaw 90 on the +y side (y up: +z then +x; x up: +y then +z).
/// The default yaw 235 views from the (-x, -y) corner so the axes at the bounds' min corner are in
/// front and point into the scene.
struct Camera {
    float target[3] = {0.0f, 0.0f, 0.0f};
    float distance = 5.0f;
    float yaw = 235.0f;
    float pitch = 20.0f;
    float fovYDeg = 40.0f;
};

enum class CameraMode {
    Fixed,  ///< The base camera every frame.
    Orbit,  ///< yaw advances by orbitDegPerFrame each frame.
};

/// A camera looking at the centre of the box [mn, mx] from far enough away that the box's bounding
/// sphere fits the vertical field of view (with a small margin; wider aspects fit horizontally too).
Camera FrameBounds(const float mn[3], const float mx[3], float fovYDeg = 40.0f, float yawDeg = 235.0f,
                   float pitchDeg = 20.0f);

/// The camera for frame `frameIndex` (0-based): base for Fixed; base with yaw + frameIndex * degPerFrame
/// (wrapped to [0, 360)) for Orbit. A pure function of the frame number, so frames can be rendered
/// in any order or in parallel processes and still match.
Camera CameraForFrame(const Camera& base, CameraMode mode, int frameIndex, float orbitDegPerFrame = 0.5f);

enum BodyShape : int { kBodySphere = 0, kBodyBox = 1 };

struct Body {
    int shape = kBodySphere;  ///< BodyShape.
    float center[3] = {0.0f, 0.0f, 0.0f};
    float radius = 1.0f;                        ///< Sphere radius (ignored for boxes).
    float halfExtents[3] = {0.5f, 0.5f, 0.5f};  ///< Box half extents in body frame (ignored for spheres).
    float orientation[4] = {1.0f, 0.0f, 0.0f, 0.0f};  ///< Unit quaternion w, x, y, z (body to world).
};

/// One frame of scene data. All arrays are structure-of-arrays, borrowed for the duration of the call.
/// Any null coordinate pointer disables that particle set; each tracer scalar may be null.
struct FrameInput {
    int vortonCount = 0;
    const float* vx = nullptr;
    const float* vy = nullptr;
    const float* vz = nullptr;

    int tracerCount = 0;
    const float* tx = nullptr;
    const float* ty = nullptr;
    const float* tz = nullptr;
    // Optional per-tracer scalars (tracerCount entries each). If any is non-null tracers use the fire
    // palette; otherwise a cool blue-white graded by depth.
    const float* smoke = nullptr;
    const float* flame = nullptr;
    const float* fuel = nullptr;
    const float* temperature = nullptr;

    std::vector<Body> bodies;

    /// Scene bounds, used for framing, fog range, clip planes, the bounds box and the ground grid.
    float boundsMin[3] = {-1.0f, -1.0f, -1.0f};
    float boundsMax[3] = {1.0f, 1.0f, 1.0f};
};

struct RenderOptions {
    int upAxis = 2;  ///< 0 = x, 1 = y, 2 = z. Vorton's gravity is along -z, hence z-up by default.

    float backgroundTop[3] = {0.09f, 0.10f, 0.15f};
    float backgroundBottom[3] = {0.01f, 0.01f, 0.02f};

    bool drawTracers = true;
    float tracerPointSize = 2.0f;
    float tracerAlpha = 0.7f;
    bool drawVortons = true;
    float vortonPointSize = 3.0f;
    float vortonColor[4] = {1.0f, 0.62f, 0.28f, 0.9f};

    bool drawPathLines = true;  ///< Master switch for both kinds of path line.
    bool drawVortonPaths = true;
    bool drawTracerPaths = true;  ///< With the fire palette, coloured by each tracer's current colour.
    float pathLineWidth = 1.0f;
    float pathLineAlpha = 0.85f;  ///< Alpha of the newest segment; fades to 0 with age.
    float vortonPathColor[3] = {1.0f, 0.75f, 0.45f};
    float tracerPathColor[3] = {0.55f, 0.8f, 1.0f};
    /// A path-line step longer than this fraction of the bounds diagonal is not drawn (recycled or
    /// teleported particles would otherwise streak across the scene). <= 0 disables the check.
    float maxPathStep = 0.2f;

    bool drawBodies = true;
    float bodyColor[3] = {0.78f, 0.74f, 0.68f};

    bool drawBounds = true;  ///< Faint wireframe of the bounds box.
    bool drawGround = true;  ///< Faint grid on the bottom face (along upAxis) of the bounds.
    bool drawAxes = true;    ///< Short x (red), y (green), z (blue) axes at the ground's min corner.

    bool fog = true;
    /// Linear fog from (distance to bounds centre + fogStart * R) to (... + fogEnd * R), R = bounds
    /// radius, towards the background colour.
    float fogStart = -0.6f;
    float fogEnd = 1.7f;

    // Fire palette normalisation: scalar / max (clamped to [0, 1]); temperature is mapped
    // (T - temperatureMin) / (temperatureMax - temperatureMin).
    float smokeMax = 1.0f;
    float flameMax = 1.0f;
    float fuelMax = 1.0f;
    float temperatureMin = 0.0f;
    float temperatureMax = 1.0f;
    float fireGlow = 0.8f;  ///< Gain of the additive flame emission (dense flame saturates to yellow-white).

    /// Text drawn top-left after readback (e.g. "frame 12  t=0.40"); empty for none.
    std::string overlayText;
    int textScale = 2;
    Rgba textColour{230, 230, 235, 255};
};

struct PathLineConfig {
    int vortonTracked = 48;  ///< Vortons with a path line.
    int tracerTracked = 96;  ///< Tracers with a path line.
    int length = 32;         ///< Frames of history per line.
};

class SceneRenderer {
public:
    /// `ctx` must outlive the renderer. Rendering size is the context size.
    explicit SceneRenderer(GLContext& ctx, const PathLineConfig& paths = PathLineConfig());

    /// Appends the frame's vorton and tracer positions to the path-line history. Call once per
    /// simulated frame; Render() itself never changes history, so re-rendering a frame is idempotent.
    void PushHistory(const FrameInput& frame);
    void ResetHistory();

    /// Draws the frame with the current history and returns the top-down RGBA image.
    /// On failure returns an empty image and LastError() says why.
    Image Render(const FrameInput& frame, const Camera& camera, const RenderOptions& options);

    /// PushHistory(frame) then Render(frame, ...): the usual per-frame call.
    Image PushAndRender(const FrameInput& frame, const Camera& camera, const RenderOptions& options);

    const std::string& LastError() const { return lastError_; }
    const PathLines& VortonPaths() const { return vortonPaths_; }
    const PathLines& TracerPaths() const { return tracerPaths_; }

private:
    struct View;  // Per-frame derived camera data (renderer.cpp).

    void DrawBackground(const RenderOptions& o);
    void DrawGuides(const FrameInput& f, const RenderOptions& o);
    void DrawBodies(const FrameInput& f, const RenderOptions& o);
    void DrawPaths(const PathLines& paths, const float rgb[3], const float* slotRgb, const RenderOptions& o,
                   const View& v);
    void DrawTracers(const FrameInput& f, const RenderOptions& o, const View& v);
    void DrawVortons(const FrameInput& f, const RenderOptions& o);

    GLContext& ctx_;
    PathLines vortonPaths_;
    PathLines tracerPaths_;
    std::string lastError_;
    // Unit sphere mesh (positions double as normals) and scratch arrays reused across frames.
    std::vector<float> sphereVerts_;
    std::vector<unsigned int> sphereIndices_;
    std::vector<float> scratchPos_;
    std::vector<float> scratchCol_;
};

}  // namespace vorton::render
