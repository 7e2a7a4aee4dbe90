// SPDX-License-Identifier: MIT
// Hello world of the Vorton library, the way a game uses it:
//  * the game owns the threads: a tbb::task_arena limited to 2 workers is passed to Simulation::Create,
//    so the fluid uses two cores of the machine and never more (the library creates no global_control);
//  * a fixed-timestep loop: frames take a variable time, the fluid advances in fixed steps of 1/60 s
//    from an accumulator (at most 4 steps per frame, so a slow frame cannot snowball);
//  * a kinematic body driven by the host: before every step the game sets the pose and velocity of its
//    paddle (a sphere on a circle), after the step it reads the impulse the fluid applied to it;
//  * every frame the renderer reads the tracer positions (read-only spans, structure of arrays) and copies
//    them into its vertex buffer.
// Run: hello_world [--frames N]   (exit code 0 when every step succeeded)
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include "vorton/vorton.h"

namespace {

// The paddle's path, chosen by the "game": a circle of radius 1 m around the ring's axis at 0.5 rad/s,
// 0.4 m above the ring's start plane, so the ring flies through the paddle's orbit.
constexpr float kOrbitRadius = 1.0f, kOrbitRate = 0.5f, kOrbitHeight = 0.4f;
vorton::Vec3 PaddlePosition(double t) {
    const float a = float(kOrbitRate * t);
    return {kOrbitRadius * std::cos(a), kOrbitRadius * std::sin(a), kOrbitHeight};
}
vorton::Vec3 PaddleVelocity(double t) {
    const float a = float(kOrbitRate * t);
    return {-kOrbitRadius * kOrbitRate * std::sin(a), kOrbitRadius * kOrbitRate * std::cos(a), 0.0f};
}

int Fail(const char* what, const vorton::Status& st) {
    std::fprintf(stderr, "hello_world: %s: %s\n", what, st.message.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 240;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
            frames = std::atoi(argv[++i]);
        } else {
            std::fprintf(stderr, "usage: hello_world [--frames N]\n");
            return 2;
        }
    }

    // The host's arena: two threads for the fluid, whatever the machine has. It must outlive the sim.
    tbb::task_arena fluidArena(2);

    vorton::Settings settings;  // Defaults: tree-grid velocity with auto-mollification, nu = 0.01 m^2/s.
    settings.maxTracers = 50000;
    vorton::Status st;
    std::unique_ptr<vorton::Simulation> sim = vorton::Simulation::Create(settings, &st, &fluidArena);
    if (!sim) return Fail("create", st);

    // A vortex ring (R = 1 m, Gamma = 4 m^2/s, ~1000 vortons) moving along +z, and 20 000 tracers around it.
    std::vector<vorton::VortonDesc> vortons;
    vorton::RingDesc ring;
    ring.count = 1000;
    if (!(st = vorton::MakeRing(ring, settings.ambientTemperature, &vortons)).ok()) return Fail("ring", st);
    if (!(st = sim->AddVortons(vortons)).ok()) return Fail("vortons", st);
    std::vector<vorton::Vec3> tracers;
    if (!(st = vorton::MakeTracerBox({-1.5f, -1.5f, -0.4f}, {1.5f, 1.5f, 0.4f}, 20000, &tracers)).ok())
        return Fail("tracers", st);
    if (!(st = sim->AddTracers(tracers)).ok()) return Fail("tracers", st);

    // The paddle: a kinematic sphere the game moves; the fluid reports what it does to it.
    vorton::BodyDesc paddle;
    paddle.mode = vorton::BodyMode::Kinematic;
    paddle.radius = 0.2f;
    paddle.mass = 0.5f;
    paddle.position = PaddlePosition(0.0);
    paddle.velocity = PaddleVelocity(0.0);
    vorton::BodyHandle paddleHandle;
    if (!(st = sim->AddBody(paddle, &paddleHandle)).ok()) return Fail("body", st);

    constexpr float kDt = 1.0f / 60.0f;  // The fluid's fixed step (s).
    constexpr int kMaxStepsPerFrame = 4;
    std::vector<float> vertexBuffer;     // What the renderer would upload: x, y, z per tracer.
    double accumulator = 0.0, gameTime = 0.0;
    vorton::Vec3 impulseSum{0, 0, 0};
    long steps = 0;
    for (int frame = 0; frame < frames; ++frame) {
        // Frame times vary (here a fixed pattern between 12 and 22 ms, so runs are reproducible; a game
        // would read its clock).
        const double frameSeconds = 0.012 + 0.010 * double((frame * 7) % 11) / 10.0;
        gameTime += frameSeconds;
        accumulator += frameSeconds;
        int stepsThisFrame = 0;
        while (accumulator >= kDt && stepsThisFrame < kMaxStepsPerFrame) {
            // The host drives the body: its pose and velocity at the start of this step.
            const double t = sim->Time();
            vorton::BodyState state;
            if (!(st = sim->GetBodyState(paddleHandle, &state)).ok()) return Fail("get body", st);
            state.position = PaddlePosition(t);
            state.velocity = PaddleVelocity(t);
            if (!(st = sim->SetBodyState(paddleHandle, state)).ok()) return Fail("set body", st);

            const vorton::StepStatus ss = sim->Step(kDt);
            if (!ss.ok()) return Fail("step", ss.status);

            // What the fluid did to the paddle: a game would apply it to its own rigid body.
            vorton::BodyImpulse impulse;
            if (!(st = sim->GetBodyImpulse(paddleHandle, &impulse)).ok()) return Fail("impulse", st);
            impulseSum += impulse.linear;
            accumulator -= kDt;
            ++stepsThisFrame;
            ++steps;
        }
        if (stepsThisFrame == kMaxStepsPerFrame) accumulator = 0.0;  // Drop the backlog of a slow frame.

        // Render: read the tracer positions (valid until the next Step) into the vertex buffer.
        const vorton::Vec3Span p = sim->TracerPositions();
        vertexBuffer.resize(3 * p.size());
        double meanZ = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            vertexBuffer[3 * i] = p.x[i];
            vertexBuffer[3 * i + 1] = p.y[i];
            vertexBuffer[3 * i + 2] = p.z[i];
            meanZ += p.z[i];
        }
        meanZ /= p.size() > 0 ? double(p.size()) : 1.0;
        if ((frame + 1) % 60 == 0 || frame + 1 == frames) {
            const vorton::Diagnostics d = sim->ComputeDiagnostics();
            std::printf("frame %4d  game %6.2f s  fluid %6.2f s (%ld steps)  ring z %.3f m  tracer mean z %.4f m  "
                        "paddle impulse (%.2e, %.2e, %.2e) N s\n",
                        frame + 1, gameTime, sim->Time(), steps, d.centroid[2], meanZ, double(impulseSum.x),
                        double(impulseSum.y), double(impulseSum.z));
        }
    }
    std::printf("vortons %zu, tracers %zu, state-hash %016" PRIx64 "\n", sim->VortonCount(), sim->TracerCount(),
                sim->StateHash());
    return 0;
}
