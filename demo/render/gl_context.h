// SPDX-License-Identifier: MIT
// Offscreen OpenGL context abstraction for the demo renderer.
//
// The renderer only needs "a current GL (compatibility profile) context with an RGBA colour buffer and
// a depth buffer of a known size". That is expressed by GLContext so the backend can be swapped:
// today there is an OSMesa backend (pure software, works with no display and no GPU). A surfaceless
// EGL backend (EGL_MESA_platform_surfaceless or EGL_EXT_platform_device + an FBO, bound with
// eglBindAPI(EGL_OPENGL_API) to get desktop GL) can be added later as another subclass plus a
// Create...Context() factory, without touching SceneRenderer; see README.md in this folder.
#pragma once

#include <memory>
#include <string>

#include "image.h"

namespace vorton::render {

class GLContext {
public:
    virtual ~GLContext() = default;

    /// Makes this context current on the calling thread. Returns false if the backend refused.
    virtual bool MakeCurrent() = 0;
    /// Size of the colour buffer the context renders into, in pixels.
    virtual int Width() const = 0;
    virtual int Height() const = 0;
    /// Short backend name for logs, e.g. "osmesa".
    virtual const char* BackendName() const = 0;

    /// Reads the current colour buffer back as a top-down RGBA8 image. GL framebuffers are
    /// bottom-up (row 0 = bottom), so rows are flipped here. The context must be current.
    /// The default implementation uses glFinish + glReadPixels, which works for every backend
    /// that renders into the default framebuffer or a bound FBO. Returns false + *err on failure.
    virtual bool ReadPixels(Image* out, std::string* err);

    GLContext(const GLContext&) = delete;
    GLContext& operator=(const GLContext&) = delete;

protected:
    GLContext() = default;
};

/// Creates an OSMesa context rendering into a w x h RGBA8 buffer with a 24-bit depth buffer and an
/// 8-bit stencil buffer, compatibility profile. The context is made current before returning.
/// Returns nullptr and sets *err (may be null) on failure (bad size, OSMesa refused, ...).
std::unique_ptr<GLContext> CreateOSMesaContext(int width, int height, std::string* err);

}  // namespace vorton::render
