// SPDX-License-Identifier: MIT
// OSMesa backend of GLContext. OSMesa renders with llvmpipe into a client-owned buffer; the same GL
// command stream on the same machine gives the same pixels, which the demo relies on for hashing.
//
// Link note: libOSMesa exports the GL entry points itself (through Mesa's glapi). Do NOT also link
// libglvnd's libGL: if it came first in link order, gl* calls would dispatch through GLX, which has
// no current context here, and would silently do nothing.
#include "gl_context.h"

#include <GL/osmesa.h>

#include <cstring>
#include <vector>

namespace vorton::render {

bool GLContext::ReadPixels(Image* out, std::string* err) {
    if (!out) {
        if (err) *err = "GLContext::ReadPixels: output image is null";
        return false;
    }
    const int w = Width(), h = Height();
    if (w <= 0 || h <= 0) {
        if (err) *err = "GLContext::ReadPixels: context has no colour buffer";
        return false;
    }
    // glFinish so the software rasteriser has completed every queued command before we read.
    glFinish();
    std::vector<uint8_t> bottomUp(static_cast<size_t>(w) * h * 4u);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    const GLenum glErr = glGetError();
    if (glErr != GL_NO_ERROR) {
        if (err) *err = "GLContext::ReadPixels: glReadPixels failed with GL error " + std::to_string(glErr);
        return false;
    }
    out->width = w;
    out->height = h;
    out->rgba.resize(bottomUp.size());
    const size_t rowBytes = static_cast<size_t>(w) * 4u;
    for (int y = 0; y < h; ++y) {
        std::memcpy(out->rgba.data() + static_cast<size_t>(y) * rowBytes,
                    bottomUp.data() + static_cast<size_t>(h - 1 - y) * rowBytes, rowBytes);
    }
    return true;
}

namespace {

class OSMesaGLContext final : public GLContext {
public:
    OSMesaGLContext(OSMesaContext ctx, int w, int h)
        : ctx_(ctx), width_(w), height_(h), buffer_(static_cast<size_t>(w) * h * 4u, 0) {}
    ~OSMesaGLContext() override {
        if (ctx_) OSMesaDestroyContext(ctx_);
    }

    bool MakeCurrent() override {
        // The buffer is owned by this object and never reallocated, so re-binding is cheap.
        return OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) == GL_TRUE;
    }
    int Width() const override { return width_; }
    int Height() const override { return height_; }
    const char* BackendName() const override { return "osmesa"; }

private:
    OSMesaContext ctx_;
    int width_, height_;
    std::vector<uint8_t> buffer_;  // OSMesa colour buffer, bottom-up RGBA8.
};

}  // namespace

std::unique_ptr<GLContext> CreateOSMesaContext(int width, int height, std::string* err) {
    auto fail = [&](const std::string& msg) {
        if (err) *err = msg;
        return std::unique_ptr<GLContext>();
    };
    // OSMesa's hard limit is OSMESA_MAX_WIDTH/HEIGHT (queried only with a current context), so guard
    // against obviously bad sizes here and let OSMesaMakeCurrent reject the rest.
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
        return fail("CreateOSMesaContext: invalid size " + std::to_string(width) + "x" +
                    std::to_string(height) + " (expected 1..16384)");
    }
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, /*depthBits=*/24, /*stencilBits=*/8,
                                               /*accumBits=*/0, /*sharelist=*/nullptr);
    if (!ctx) return fail("CreateOSMesaContext: OSMesaCreateContextExt(OSMESA_RGBA, depth 24) failed");
    std::unique_ptr<GLContext> result(new OSMesaGLContext(ctx, width, height));
    if (!result->MakeCurrent()) {
        return fail("CreateOSMesaContext: OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                    std::to_string(height));
    }
    // Keep OSMesa's default Y-up row order (matches glReadPixels); ReadPixels flips to top-down.
    OSMesaPixelStore(OSMESA_Y_UP, 1);
    return result;
}

}  // namespace vorton::render
