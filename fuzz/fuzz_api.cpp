// SPDX-License-Identifier: MIT
// Fuzz target: random sequences of API calls with arbitrary (also non-finite) arguments. Every call must
// return a status, never crash; a rejected call must leave the state hash unchanged.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "vorton/vorton.h"

namespace {

struct Reader {
    const std::uint8_t* p;
    std::size_t n;
    bool Empty() const { return n == 0; }
    std::uint8_t Byte() {
        if (!n) return 0;
        --n;
        return *p++;
    }
    float Float() {
        // Half of the time a "nice" value, otherwise raw bits (NaN, inf, denormals, huge).
        const std::uint8_t mode = Byte();
        std::uint32_t bits = 0;
        for (int i = 0; i < 4; ++i) bits = (bits << 8) | Byte();
        if (mode & 1) {
            float f;
            std::memcpy(&f, &bits, 4);
            return f;
        }
        return float(int(bits % 2001) - 1000) / 100.0f;
    }
    vorton::Vec3 Vec() { return {Float(), Float(), Float()}; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace vorton;
    Reader r{data, size};
    Settings s;
    s.threads = 1 + r.Byte() % 3;
    s.velocityMethod = VelocityMethod(r.Byte() % 6);  // includes one invalid value
    s.mollify = r.Byte() % 2 ? r.Float() : 2.0f;
    s.viscosity = r.Byte() % 2 ? r.Float() : 0.0f;
    // Always a capacity: without one an emitter with a huge rate * dt is allowed up to 2^30 particles, which
    // is what was asked but exceeds the fuzzer's memory limit (found by fuzzing: out-of-memory).
    s.maxVortons = r.Byte() % 4 == 0 ? 64 : 256;  // crowded vortons cost O(n^2) per PSE pass (fuzz_scene.cpp)
    s.maxTracers = 8192;
    Status st;
    auto sim = Simulation::Create(s, &st);
    if (!sim) {
        if (st.ok()) __builtin_trap();
        return 0;
    }
    for (int call = 0; call < 32 && !r.Empty(); ++call) {
        const std::uint64_t before = sim->StateHash();
        switch (r.Byte() % 7) {
            case 0: {
                std::vector<VortonDesc> v(r.Byte() % 24);
                for (auto& d : v) {
                    d.position = r.Vec();
                    d.vorticity = r.Vec();
                    d.radius = r.Float();
                }
                if (!sim->AddVortons(v).ok() && sim->StateHash() != before) __builtin_trap();
                break;
            }
            case 1: {
                std::vector<Vec3> t(r.Byte() % 24);
                for (auto& p : t) p = r.Vec();
                if (!sim->AddTracers(t).ok() && sim->StateHash() != before) __builtin_trap();
                break;
            }
            case 2: {
                const float dt = r.Float();
                const StepStatus ss = sim->Step(dt);
                if (ss.status.code == StatusCode::InvalidArgument && sim->StateHash() != before) __builtin_trap();
                break;
            }
            case 3: {
                BodyDesc b;
                b.shape = BodyShape(r.Byte() % 3);  // includes one invalid value
                b.mode = BodyMode(r.Byte() % 4);
                b.position = r.Vec();
                b.radius = r.Float();
                b.halfExtents = r.Vec();
                b.mass = r.Float();
                b.velocity = r.Vec();
                b.angularVelocity = r.Vec();
                BodyHandle h;
                if (!sim->AddBody(b, &h).ok() && sim->StateHash() != before) __builtin_trap();
                if (h.valid() && r.Byte() % 4 == 0 && !sim->RemoveBody(h).ok()) __builtin_trap();
                break;
            }
            case 4: {
                EmitterDesc e;
                e.type = EmitterType(r.Byte() % 2);
                e.rate = r.Float();
                e.maxAge = r.Float();
                e.min = r.Vec();
                e.max = r.Vec();
                e.velocity = r.Vec();
                e.vorticity = r.Vec();
                if (!sim->AddEmitter(e).ok() && sim->StateHash() != before) __builtin_trap();
                break;
            }
            case 5: {
                // Snapshot round trip, then a corrupted copy: restoring the intact one keeps the hash; a
                // corrupted one is either rejected (state unchanged) or, if the flipped byte was in a float
                // payload, accepted as some other valid state.
                std::vector<std::uint8_t> snap;
                if (!sim->SaveSnapshot(&snap).ok()) break;
                const Status rs = sim->RestoreSnapshot(snap.data(), snap.size());
                if (!rs.ok() || sim->StateHash() != before) {
                    std::fprintf(stderr, "snapshot round trip: %s (hash %016llx -> %016llx)\n", rs.message.c_str(),
                                 (unsigned long long)before, (unsigned long long)sim->StateHash());
                    __builtin_trap();
                }
                if (snap.empty()) break;
                std::vector<std::uint8_t> bad = snap;
                const std::size_t at = (std::size_t(r.Byte()) << 8 | r.Byte()) % bad.size();
                bad[at] ^= std::uint8_t(1u << (r.Byte() % 8));
                if (r.Byte() % 2) bad.resize(at);  // or truncated there
                if (!sim->RestoreSnapshot(bad.data(), bad.size()).ok() && sim->StateHash() != before)
                    __builtin_trap();
                break;
            }
            default:
                (void)sim->ComputeDiagnostics();
                break;
        }
    }
    return 0;
}
