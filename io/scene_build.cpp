// SPDX-License-Identifier: MIT
// From a parsed scene to a running simulation: the particles of its distributions (rescaled to requested
// counts) and Simulation::Create with its emitters and bodies (scene.h). The parser is scene.cpp.
#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vorton::io {

Status BuildParticles(const Scene& scene, long vortonCount, long tracerCount, std::vector<VortonDesc>* vortons,
                      std::vector<Vec3>* tracers) {
    long scalable = 0;
    for (const auto& d : scene.vortons) {
        using T = VortonDistribution::Type;
        scalable += d.type == T::Ring ? d.ring.count : d.type == T::GaussianBlob ? d.blob.count
                                                  : d.type == T::NoiseBox      ? d.noise.count
                                                  : d.type == T::Sheet         ? d.sheet.count
                                                  : d.type == T::Tube          ? d.tube.count
                                                                               : 0;
    }
    const double vscale = vortonCount > 0 && scalable > 0 ? double(vortonCount) / double(scalable) : 1.0;
    auto scaled = [&](int c) { return std::max(1, int(std::lround(c * vscale))); };
    const float t0 = scene.settings.ambientTemperature;
    // Each distribution with its count rescaled, made by its generator.
    auto make = [&](auto desc, auto generate) {
        desc.count = scaled(desc.count);
        return generate(desc);
    };
    for (const auto& d : scene.vortons) {
        Status st;
        switch (d.type) {
            case VortonDistribution::Type::Ring:
                st = make(d.ring, [&](const RingDesc& r) { return MakeRing(r, t0, vortons); });
                break;
            case VortonDistribution::Type::GaussianBlob:
                st = make(d.blob, [&](const GaussianBlobDesc& b) { return MakeGaussianBlob(b, t0, vortons); });
                break;
            case VortonDistribution::Type::NoiseBox:
                st = make(d.noise, [&](const NoiseBoxDesc& n) { return MakeNoiseBox(n, vortons); });
                break;
            case VortonDistribution::Type::Sheet:
                st = make(d.sheet, [&](const SheetDesc& sh) { return MakeSheet(sh, t0, vortons); });
                break;
            case VortonDistribution::Type::Tube:
                st = make(d.tube, [&](const TubeDesc& tb) { return MakeTube(tb, t0, vortons); });
                break;
            case VortonDistribution::Type::Single:
                vortons->insert(vortons->end(), d.singles.begin(), d.singles.end());
                break;
        }
        if (!st.ok()) return st;
    }
    long tracerTotal = 0;
    for (const auto& d : scene.tracers) tracerTotal += d.count;
    const double tscale = tracerCount >= 0 && tracerTotal > 0 ? double(tracerCount) / double(tracerTotal) : 1.0;
    for (const auto& d : scene.tracers) {
        const int c = tracerCount >= 0 ? int(std::lround(d.count * tscale)) : d.count;
        const Status st = MakeTracerBox(d.min, d.max, c, tracers);
        if (!st.ok()) return st;
    }
    return {};
}

namespace {

std::unique_ptr<Simulation> Create(const Scene& scene, long vortonCount, long tracerCount, Status* status,
                                   tbb::task_arena* hostArena) {
    std::vector<VortonDesc> v;
    std::vector<Vec3> t;
    Status st = BuildParticles(scene, vortonCount, tracerCount, &v, &t);
    std::unique_ptr<Simulation> sim;
    Settings settings = scene.settings;
    if (!scene.bodies.empty() && settings.tracerVolume == 0.0f) {
        // Tracer mass for body coupling: the fluid volume the tracer boxes fill, shared by their tracers.
        double volume = 0.0;
        for (const auto& d : scene.tracers) {
            double boxVolume = 1.0;
            for (int a = 0; a < 3; ++a)
                if (d.max[a] > d.min[a]) boxVolume *= double(d.max[a]) - d.min[a];
            if (d.count > 0) volume += boxVolume;
        }
        if (!t.empty() && volume > 0) settings.tracerVolume = float(volume / double(t.size()));
    }
    if (st.ok()) sim = Simulation::Create(settings, &st, hostArena);
    if (st.ok()) st = sim->AddVortons(v);
    if (st.ok()) st = sim->AddTracers(t);
    for (std::size_t i = 0; st.ok() && i < scene.bodies.size(); ++i) {
        st = sim->AddBody(scene.bodies[i]);
        if (!st.ok()) st = Status::Invalid("$.bodies[" + std::to_string(i) + "]: " + st.message);
    }
    for (std::size_t i = 0; st.ok() && i < scene.emitters.size(); ++i) {
        st = sim->AddEmitter(scene.emitters[i]);
        if (!st.ok()) st = Status::Invalid("$.emitters[" + std::to_string(i) + "]: " + st.message);
    }
    if (status) *status = st;
    return st.ok() ? std::move(sim) : nullptr;
}

}  // namespace

bool HasGaussianCore(const Scene& scene) {
    using T = VortonDistribution::Type;
    for (const auto& d : scene.vortons)
        if ((d.type == T::Ring && d.ring.profile == RingProfile::Gaussian) ||
            (d.type == T::Tube && d.tube.profile == RingProfile::Gaussian))
            return true;
    return false;
}

std::unique_ptr<Simulation> CreateSimulation(const Scene& scene, long vortonCount, long tracerCount, Status* status,
                                             tbb::task_arena* hostArena) {
    if (!scene.AccountsCores() || !HasGaussianCore(scene)) return Create(scene, vortonCount, tracerCount, status, hostArena);
    // Core accounting: the kernel core of the particles as built, then the same lattices with the Gaussian
    // cores sampled narrower by it (the positions do not change, so neither do the grid and the core).
    std::vector<VortonDesc> v;
    std::vector<Vec3> t;
    if (Status st = BuildParticles(scene, vortonCount, tracerCount, &v, &t); !st.ok()) {
        if (status) *status = st;
        return nullptr;
    }
    const float core = Simulation::KernelCoreLength(scene.settings, v, t);
    Scene accounted = scene;
    for (auto& d : accounted.vortons) {
        d.ring.accountCore = d.tube.accountCore = true;
        d.ring.kernelCore = d.tube.kernelCore = core;
    }
    return Create(accounted, vortonCount, tracerCount, status, hostArena);
}

}  // namespace vorton::io
