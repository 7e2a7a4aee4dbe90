// SPDX-License-Identifier: MIT
// Byte-level format of snapshots (src/simulation/snapshot.cpp): little-endian writer and bounds-checked reader
// driven by one field list per type, so that what is written and what is read can never drift apart.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/arrays.h"
#include "vorton/body.h"
#include "vorton/emitter.h"

namespace vorton::detail::snapshot {

inline std::uint64_t Fnv(const std::uint8_t* p, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

inline std::uint32_t FloatBits(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
}

// --- Symmetric serialisation: one field list drives both the writer and the reader ----------------------
class Writer {
public:
    static constexpr bool kReading = false;
    std::vector<std::uint8_t> out;
    void U32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
    }
    void U64(std::uint64_t v) {
        for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
    }
    void U8(std::uint8_t v) { out.push_back(v); }
    void F(float v) { U32(FloatBits(v)); }
    void D(double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, 8);
        U64(b);
    }
    void B(bool v) { U8(v ? 1 : 0); }
    void V(Vec3 v) {
        F(v.x);
        F(v.y);
        F(v.z);
    }
    void Q(Quat q) {
        F(q.w);
        F(q.x);
        F(q.y);
        F(q.z);
    }
    template <class E>
    void E32(E e) {
        U32(std::uint32_t(e));
    }
    void Count(std::size_t n) { U64(n); }
    void Floats(const std::vector<float>& a) {
        U64(a.size());
        const std::size_t at = out.size();
        out.resize(at + 4 * a.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            const std::uint32_t b = FloatBits(a[i]);
            for (int k = 0; k < 4; ++k) out[at + 4 * i + k] = std::uint8_t(b >> (8 * k));
        }
    }
    void Arr3(const Vec3Array& a) {
        Floats(a.x);
        Floats(a.y);
        Floats(a.z);
    }
};

class Reader {
public:
    static constexpr bool kReading = true;
    Reader(const std::uint8_t* p, std::size_t n) : mP(p), mN(n) {}
    bool ok = true;
    std::size_t Remaining() const { return mN - mAt; }
    bool Take(std::size_t n, const std::uint8_t** p) {
        if (!ok || n > Remaining()) {
            ok = false;
            return false;
        }
        *p = mP + mAt;
        mAt += n;
        return true;
    }
    void U32(std::uint32_t& v) {
        const std::uint8_t* p;
        v = 0;
        if (Take(4, &p))
            for (int i = 0; i < 4; ++i) v |= std::uint32_t(p[i]) << (8 * i);
    }
    void U64(std::uint64_t& v) {
        const std::uint8_t* p;
        v = 0;
        if (Take(8, &p))
            for (int i = 0; i < 8; ++i) v |= std::uint64_t(p[i]) << (8 * i);
    }
    void U8(std::uint8_t& v) {
        const std::uint8_t* p;
        v = Take(1, &p) ? *p : 0;
    }
    void F(float& v) {
        std::uint32_t b;
        U32(b);
        std::memcpy(&v, &b, 4);
    }
    void D(double& v) {
        std::uint64_t b;
        U64(b);
        std::memcpy(&v, &b, 8);
    }
    void B(bool& v) {
        std::uint8_t b;
        U8(b);
        if (b > 1) ok = false;
        v = b == 1;
    }
    void V(Vec3& v) {
        F(v.x);
        F(v.y);
        F(v.z);
    }
    void Q(Quat& q) {
        F(q.w);
        F(q.x);
        F(q.y);
        F(q.z);
    }
    template <class E>
    void E32(E& e) {
        std::uint32_t v;
        U32(v);
        e = E(v);
    }
    // A count of items of at least `minBytes` each: more than the rest of the file can hold is truncation
    // (so a corrupted count never triggers a huge allocation).
    void Count(std::size_t& n, std::size_t minBytes) {
        std::uint64_t v;
        U64(v);
        if (ok && v > Remaining() / minBytes) ok = false;
        n = ok ? std::size_t(v) : 0;
    }
    void Floats(std::vector<float>& a) {
        std::size_t n;
        Count(n, 4);
        const std::uint8_t* p;
        if (!Take(4 * n, &p)) return;
        a.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint32_t b = 0;
            for (int k = 0; k < 4; ++k) b |= std::uint32_t(p[4 * i + k]) << (8 * k);
            std::memcpy(&a[i], &b, 4);
        }
    }
    void Arr3(Vec3Array& a) {
        Floats(a.x);
        Floats(a.y);
        Floats(a.z);
    }

private:
    const std::uint8_t* mP;
    std::size_t mN, mAt = 0;
};

template <class Io, class D>
void EmitterFields(Io& io, D& d) {
    io.E32(d.type);
    io.F(d.rate);
    io.F(d.maxAge);
    io.F(d.period);
    io.F(d.duty);
    io.E32(d.shape);
    io.V(d.min);
    io.V(d.max);
    io.V(d.center);
    io.V(d.axis);
    io.F(d.ringRadius);
    io.F(d.ringWidth);
    io.F(d.ringHeight);
    io.V(d.velocity);
    io.V(d.velocitySpread);
    io.V(d.vorticity);
    io.V(d.vorticitySpread);
    io.F(d.radius);
    io.F(d.temperature);
    io.F(d.temperatureSpread);
    io.F(d.fuel);
    io.F(d.fuelSpread);
    io.F(d.flame);
    io.F(d.flameSpread);
    io.U64(d.seed);
}

template <class Io, class D>
void BodyFields(Io& io, D& d) {
    io.E32(d.shape);
    io.E32(d.mode);
    io.V(d.position);
    io.Q(d.orientation);
    io.F(d.radius);
    io.V(d.halfExtents);
    io.F(d.mass);
    io.V(d.velocity);
    io.V(d.angularVelocity);
    io.F(d.temperature);
    io.F(d.heatCapacity);
    io.F(d.conductivity);
    io.F(d.boundaryThickness);
    io.F(d.boundaryGain);
    io.F(d.spin);
}

template <class Io, class I>
void ImpulseFields(Io& io, I& i) {
    io.V(i.linear);
    io.V(i.angular);
    io.V(i.linearFromVortons);
    io.V(i.angularFromVortons);
    io.D(i.heat);
    io.U32(i.vortonContacts);
    io.U32(i.tracerContacts);
}

}  // namespace vorton::detail::snapshot
