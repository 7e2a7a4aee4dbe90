// SPDX-License-Identifier: MIT
// Fuzz target: random sequences of API calls with arbitrary (also non-finite) arguments. Every call must
// return a status, never crash; a rejected call must leave the state hash unchanged.
#include <cmath>
#include <cstdint>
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
    s.maxVortons = r.Byte() % 4 == 0 ? 64 : 0;
    Status st;
    auto sim = Simulation::Create(s, &st);
    if (!sim) {
        if (st.ok()) __builtin_trap();
        return 0;
    }
    for (int call = 0; call < 32 && !r.Empty(); ++call) {
        const std::uint64_t before = sim->StateHash();
        switch (r.Byte() % 4) {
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
            default:
                (void)sim->ComputeDiagnostics();
                break;
        }
    }
    return 0;
}
