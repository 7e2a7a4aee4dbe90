// SPDX-License-Identifier: MIT
// SceneRenderer passes for the static scenery: background gradient, orientation guides (bounds box,
// ground grid, axes) and the lit rigid bodies. Split from renderer.cpp only to keep files short;
// the draw-order and state rules described there apply here too.
#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "camera_math.h"
#include "renderer.h"

namespace vorton::render {

namespace {

float Lerp(float a, float b, float t) {
    return a + (b - a) * t;
}
bool Finite3(float x, float y, float z) {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

}  // namespace

void SceneRenderer::DrawBackground(const RenderOptions& o) {
    // Full-screen quad in clip space, vertical gradient, no depth.
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glBegin(GL_QUADS);
    glColor3fv(o.backgroundBottom);
    glVertex2f(-1.0f, -1.0f);
    glVertex2f(1.0f, -1.0f);
    glColor3fv(o.backgroundTop);
    glVertex2f(1.0f, 1.0f);
    glVertex2f(-1.0f, 1.0f);
    glEnd();
    glDepthMask(GL_TRUE);
}

void SceneRenderer::DrawGuides(const FrameInput& f, const RenderOptions& o) {
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && std::isfinite(f.boundsMin[i]) && f.boundsMin[i] <= f.boundsMax[i];
    if (!ok) return;
    const float* lo = f.boundsMin;
    const float* hi = f.boundsMax;
    glEnable(GL_BLEND);
    glDepthMask(GL_FALSE);
    glLineWidth(1.0f);
    if (o.drawBounds) {
        glColor4f(0.55f, 0.6f, 0.72f, 0.35f);
        glBegin(GL_LINES);
        for (int axis = 0; axis < 3; ++axis) {
            const int p = (axis + 1) % 3, q = (axis + 2) % 3;
            for (int k = 0; k < 4; ++k) {
                float a[3], b[3];
                a[p] = b[p] = (k & 1) ? hi[p] : lo[p];
                a[q] = b[q] = (k & 2) ? hi[q] : lo[q];
                a[axis] = lo[axis];
                b[axis] = hi[axis];
                glVertex3fv(a);
                glVertex3fv(b);
            }
        }
        glEnd();
    }
    const int up = (o.upAxis >= 0 && o.upAxis <= 2) ? o.upAxis : 2;
    const int ga = (up + 1) % 3, gb = (up + 2) % 3;
    if (o.drawGround) {
        // 10 x 10 grid on the floor of the bounds: gives perspective and a sense of scale.
        constexpr int kDiv = 10;
        glColor4f(0.45f, 0.5f, 0.6f, 0.16f);
        glBegin(GL_LINES);
        for (int k = 0; k <= kDiv; ++k) {
            const float t = static_cast<float>(k) / kDiv;
            float a[3], b[3];
            a[up] = b[up] = lo[up];
            a[ga] = b[ga] = Lerp(lo[ga], hi[ga], t);
            a[gb] = lo[gb];
            b[gb] = hi[gb];
            glVertex3fv(a);
            glVertex3fv(b);
            a[gb] = b[gb] = Lerp(lo[gb], hi[gb], t);
            a[ga] = lo[ga];
            b[ga] = hi[ga];
            glVertex3fv(a);
            glVertex3fv(b);
        }
        glEnd();
    }
    if (o.drawAxes) {
        float len = hi[0] - lo[0];
        len = std::min(len, std::min(hi[1] - lo[1], hi[2] - lo[2]));
        len = 0.25f * std::max(len, 1e-3f);
        glLineWidth(2.0f);
        glBegin(GL_LINES);
        for (int axis = 0; axis < 3; ++axis) {
            glColor4f(axis == 0 ? 0.95f : 0.2f, axis == 1 ? 0.85f : 0.2f, axis == 2 ? 1.0f : 0.25f, 0.8f);
            float a[3] = {lo[0], lo[1], lo[2]};
            float b[3] = {lo[0], lo[1], lo[2]};
            b[axis] += len;
            glVertex3fv(a);
            glVertex3fv(b);
        }
        glEnd();
        glLineWidth(1.0f);
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

void SceneRenderer::DrawBodies(const FrameInput& f, const RenderOptions& o) {
    if (f.bodies.empty()) return;
    // Light fixed relative to the viewer (upper left, slightly in front) so bodies always read as
    // shaded volumes whatever the orbit angle: set the position with an identity modelview.
    glPushMatrix();
    glLoadIdentity();
    const float lightPos[4] = {-0.45f, 0.6f, 0.65f, 0.0f};
    const float ambient[4] = {0.22f, 0.22f, 0.25f, 1.0f};
    const float diffuse[4] = {0.85f, 0.83f, 0.8f, 1.0f};
    const float specular[4] = {0.35f, 0.35f, 0.35f, 1.0f};
    const float noAmbient[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, noAmbient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
    glLightfv(GL_LIGHT0, GL_POSITION, lightPos);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
    glPopMatrix();
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);  // Scaled spheres and non-uniform boxes would otherwise darken.
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const float matSpec[4] = {0.4f, 0.4f, 0.4f, 1.0f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, matSpec);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32.0f);
    glColor4f(o.bodyColor[0], o.bodyColor[1], o.bodyColor[2], 1.0f);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);

    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    for (const Body& b : f.bodies) {
        if (!Finite3(b.center[0], b.center[1], b.center[2])) continue;
        float rot[16];
        detail::QuatMatrix(b.orientation, rot);
        glPushMatrix();
        glTranslatef(b.center[0], b.center[1], b.center[2]);
        glMultMatrixf(rot);
        if (b.shape == kBodyBox) {
            const float* e = b.halfExtents;
            if (!(e[0] > 0.0f && e[1] > 0.0f && e[2] > 0.0f)) {
                glPopMatrix();
                continue;
            }
            glScalef(e[0], e[1], e[2]);
            // Unit cube [-1, 1]^3, one quad per face, counter-clockwise from outside.
            glDisableClientState(GL_VERTEX_ARRAY);
            glDisableClientState(GL_NORMAL_ARRAY);
            glBegin(GL_QUADS);
            for (int axis = 0; axis < 3; ++axis) {
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    const int p = (axis + 1) % 3, q = (axis + 2) % 3;
                    float n[3] = {0.0f, 0.0f, 0.0f};
                    n[axis] = static_cast<float>(sgn);
                    glNormal3fv(n);
                    // Corners in (p, q) order; reversing for the negative face keeps CCW winding.
                    const float cs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
                    for (int k = 0; k < 4; ++k) {
                        const int kk = sgn > 0 ? k : 3 - k;
                        float vtx[3];
                        vtx[axis] = static_cast<float>(sgn);
                        vtx[p] = cs[kk][0];
                        vtx[q] = cs[kk][1];
                        glVertex3fv(vtx);
                    }
                }
            }
            glEnd();
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
        } else {
            if (!(b.radius > 0.0f)) {
                glPopMatrix();
                continue;
            }
            glScalef(b.radius, b.radius, b.radius);
            glVertexPointer(3, GL_FLOAT, 0, sphereVerts_.data());
            glNormalPointer(GL_FLOAT, 0, sphereVerts_.data());
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(sphereIndices_.size()), GL_UNSIGNED_INT,
                           sphereIndices_.data());
        }
        glPopMatrix();
    }
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisable(GL_CULL_FACE);
    glDisable(GL_COLOR_MATERIAL);
    glDisable(GL_NORMALIZE);
    glDisable(GL_LIGHT0);
    glDisable(GL_LIGHTING);
}

}  // namespace vorton::render
