// SPDX-License-Identifier: MIT
// Snapshots (vorton/snapshot.h, docs/robustness.md "Snapshots"). Binary layout, all little-endian:
//
//   header (48 bytes)  magic "VORTSNAP" | u32 version | u32 header size | u64 layout hash |
//                      u64 settings hash | u64 payload size | u64 checksum
//   payload            settings (u32 count, u64 bits per field, threads excluded) | clock (step, time) |
//                      ages present | vorton channels | jerk | tracer channels | emitters | bodies | velocity
//
// The particle channels are those of the sets (core/particle_sets.h), in table order, all but scratch: a
// channel added to a set is saved, restored and validated without a change here, and its name enters the
// layout hash.
//
// Arrays are u64 length + raw IEEE bits, so a restored state is bit-identical. The layout hash is FNV-1a
// of a description of the layout (section names, channel names and the settings field names), so a build whose state has
// a different shape rejects the file; the checksum (FNV-1a over header bytes 0..39 and the payload)
// rejects truncated or corrupted files. Restore parses into a scratch Impl, validates everything (sizes,
// channels present exactly when the settings enable them, capacities, descriptions, finiteness), and only
// then copies into the simulation (into the existing, possibly reserved, arrays: a fixed capacity keeps its
// addresses), so a rejected snapshot leaves the simulation unchanged.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <algorithm>
#include <new>
#include <string>
#include <vector>

#include "core/finite.h"
#include "simulation/diagnostics.h"
#include "simulation/simulation_impl.h"
#include "simulation/snapshot_format.h"
#include "vorton/snapshot.h"

namespace vorton {

namespace {

using detail::snapshot::BodyFields;
using detail::snapshot::EmitterFields;
using detail::snapshot::FloatBits;
using detail::snapshot::Fnv;
using detail::snapshot::ImpulseFields;
using detail::snapshot::Reader;
using detail::snapshot::Writer;

constexpr char kMagic[8] = {'V', 'O', 'R', 'T', 'S', 'N', 'A', 'P'};
constexpr std::size_t kHeaderSize = 48;

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

// --- Settings: every field that influences results, by name (threads excluded: bits never depend on it) ---
struct Field {
    std::string name;
    std::uint64_t bits;
    double value;
    bool isFloat;
};

std::vector<Field> SettingsFields(const Settings& s) {
    std::vector<Field> f;
    auto F = [&](const std::string& n, float v) { f.push_back({n, FloatBits(v), double(v), true}); };
    auto I = [&](const std::string& n, long long v) { f.push_back({n, std::uint64_t(v), double(v), false}); };
    auto V = [&](const std::string& n, Vec3 v) {
        for (int a = 0; a < 3; ++a) F(n + "[" + char('0' + a) + "]", v[a]);
    };
    I("velocityMethod", int(s.velocityMethod));
    F("mollify", s.mollify);
    F("theta", s.theta);
    I("leaf", int(s.leaf));
    I("poissonBoundary", int(s.poissonBoundary));
    F("poissonTolerance", s.poissonTolerance);
    I("poissonMaxCycles", s.poissonMaxCycles);
    I("regrid", int(s.regrid));
    I("integrator", int(s.integrator));
    F("viscosity", s.viscosity);
    I("stretching", s.stretching);
    F("stretchLimit", s.stretchLimit);
    I("remeshInterval", s.remeshInterval);
    F("remeshSpacing", s.remeshSpacing);
    F("remeshThreshold", s.remeshThreshold);
    F("remeshFilter", s.remeshFilter);
    F("remeshDropFraction", s.remeshDropFraction);
    F("remeshGrowth", s.remeshGrowth);
    F("smagorinsky", s.smagorinsky);
    I("sfsModel", int(s.sfsModel));
    F("relaxation", s.relaxation);
    V("ambientVelocity", s.ambientVelocity);
    V("gravity", s.gravity);
    F("ambientDensity", s.ambientDensity);
    F("ambientTemperature", s.ambientTemperature);
    F("tracerVolume", s.tracerVolume);
    I("heat", s.heat);
    F("diffusivity", s.diffusivity);
    I("buoyancy", s.buoyancy);
    F("buoyancyGain", s.buoyancyGain);
    I("combustion", s.combustion);
    const CombustionSettings& c = s.combustionConstants;
    F("combustionConstants.activationTemperature", c.activationTemperature);
    F("combustionConstants.combustionRate", c.combustionRate);
    F("combustionConstants.smokeTemperature", c.smokeTemperature);
    F("combustionConstants.smokeRate", c.smokeRate);
    F("combustionConstants.heatOfCombustion", c.heatOfCombustion);
    F("combustionConstants.specificHeat", c.specificHeat);
    I("adaptiveSubsteps", s.adaptiveSubsteps);
    F("substepCfl", s.substepCfl);
    F("substepGradient", s.substepGradient);
    I("maxSubsteps", s.maxSubsteps);
    I("maxVortons", s.maxVortons);
    I("maxTracers", s.maxTracers);
    I("trackJerk", s.trackJerk);
    return f;
}

template <class Set>
std::string ChannelNames(const Set& set) {
    std::string d;
    set.ForEachChannel([&](int, const detail::ChannelInfo& info, detail::ChannelArrays) {
        if (info.kind == detail::ChannelKind::kScratch) return;
        d += std::string(d.empty() ? "" : ",") + info.name + (info.components == 3 ? "[3]" : "");
    });
    return d;
}

std::string LayoutDescription(const Settings& s) {
    std::string d = "vorton-snapshot|2|settings";
    for (const Field& f : SettingsFields(s)) d += ":" + f.name;
    d += "|clock:step,time|remesh:budget,spacing|ages:has|vortons:" + ChannelNames(detail::VortonSet{}) + "|jerk:count,mean,rms,valid" +
         "|tracers:" + ChannelNames(detail::TracerSet{}) + "|emitters:next,id,desc25,carry,emitted" +
         "|bodies:next,volume,id,desc20,impulse8,heatTotal|velocity:coreLength";
    return d;
}

std::uint64_t SettingsHash(const Settings& s) {
    std::uint64_t h = Fnv(nullptr, 0);
    for (const Field& f : SettingsFields(s)) {
        std::uint8_t b[8];
        for (int i = 0; i < 8; ++i) b[i] = std::uint8_t(f.bits >> (8 * i));
        h = Fnv(b, 8, h);
    }
    return h;
}

// Every channel of a particle set but scratch, in table order (const for the writer).
template <class Io, class Set>
void ParticleFields(Io& io, Set& set) {
    set.ForEachChannel([&](int, const detail::ChannelInfo& info, detail::ChannelArrays a) {
        if (info.kind == detail::ChannelKind::kScratch) return;
        for (int k = 0; k < a.components; ++k) io.Floats(*a.c[k]);
    });
}

// Everything after the settings. S is Simulation::Impl (const for the writer).
template <class Io, class S>
void StateFields(Io& io, S& s) {
    io.U64(s.step);
    io.D(s.time);
    io.U64(s.remeshState.budget);
    io.D(s.remeshState.spacing);
    // The particles: presence of the age channels (the others follow the settings), every saved channel.
    if constexpr (Io::kReading) {
        bool ages = false;
        io.B(ages);
        if (ages) {
            s.vortons.EnableAges();
            s.tracers.EnableAges();
        }
    } else {
        io.B(s.vortons.HasAges());
    }
    ParticleFields(io, s.vortons);
    // The jerk history's count and the last jerk.
    if constexpr (Io::kReading) {
        std::uint32_t c;
        io.U32(c);
        s.vortons.historyCount = int(std::min<std::uint32_t>(c, 1u << 30));
    } else {
        io.U32(std::uint32_t(s.vortons.historyCount));
    }
    io.D(s.jerk.jerkMean);
    io.D(s.jerk.jerkRms);
    io.B(s.jerk.jerkValid);
    ParticleFields(io, s.tracers);
    // Emitters: description, carry-over and emission counter (the RNG key).
    io.U32(s.emitters.nextId);
    if constexpr (Io::kReading) {
        std::size_t n;
        io.Count(n, 100);
        s.emitters.items.resize(n);
    } else {
        io.Count(s.emitters.items.size());
    }
    for (auto& e : s.emitters.items) {
        io.U32(e.id);
        EmitterFields(io, e.desc);
        io.D(e.carry);
        io.U64(e.emitted);
    }
    // Bodies: state, last impulse, heat bookkeeping; the automatic tracer volume.
    io.U32(s.nextBodyId);
    io.F(s.tracerVolumeAuto);
    if constexpr (Io::kReading) {
        std::size_t n;
        io.Count(n, 100);
        s.bodies.resize(n);
    } else {
        io.Count(s.bodies.size());
    }
    for (auto& b : s.bodies) {
        io.U32(b.handle.id);
        BodyFields(io, b.desc);
        ImpulseFields(io, b.impulse);
        io.D(b.heatTotal);
    }
    // The core radius of the last step (SampleVelocity between steps uses it).
    io.F(s.velocity.coreLength);
}

Status Bad(const std::string& what) { return Status::Invalid("snapshot: " + what); }

// Channel lengths of a parsed set: a state channel holds one value per particle when present and none when
// absent; a carry may be stale (any length: its stage restarts it); the history channels hold equal
// lengths for the valid steps.
template <class Set>
Status ValidateChannels(const Set& set) {
    const std::size_t n = set.Count();
    std::string bad;
    int history = 0;
    std::size_t historyLength = 0;
    set.ForEachChannel([&](int c, const detail::ChannelInfo& info, detail::ChannelArrays a) {
        if (!bad.empty() || info.kind == detail::ChannelKind::kScratch) return;
        const std::string name = std::string(Set::kKind) + " " + info.name;
        for (int k = 1; k < a.components; ++k)
            if (a.c[k]->size() != a.size()) bad = name + ": components differ in length";
        if (!bad.empty()) return;
        const std::size_t expected = set.Has(c) ? n : 0;
        if (info.kind == detail::ChannelKind::kState && a.size() != expected)
            bad = name + ": " + std::to_string(a.size()) + " values, expected " + std::to_string(expected) +
                  " (the particle count when the settings enable the channel, else none)";
        if (info.kind == detail::ChannelKind::kHistory) {
            if (history == 0) historyLength = a.size();
            if (history < set.historyCount && a.size() != historyLength) bad = name + ": history lengths differ";
            if (!set.Has(c) && a.size() != 0) bad = name + ": present without settings.trackJerk";
            ++history;
        }
    });
    if (bad.empty() && (set.historyCount < 0 || set.historyCount > history))
        bad = std::string(Set::kKind) + " history count " + std::to_string(set.historyCount);
    return bad.empty() ? Status{} : Bad(bad);
}

// Sizes, channels, capacities, descriptions and finiteness of a parsed state.
Status ValidateState(const Simulation::Impl& t) {
    const Settings& set = t.settings;
    const std::size_t n = t.vortons.Count(), m = t.tracers.Count();
    Status st = ValidateChannels(t.vortons);
    if (st.ok()) st = ValidateChannels(t.tracers);
    if (!st.ok()) return st;
    if (set.maxVortons && n > set.maxVortons)
        return Bad(std::to_string(n) + " vortons exceed settings.maxVortons = " + std::to_string(set.maxVortons));
    if (set.maxTracers && m > set.maxTracers)
        return Bad(std::to_string(m) + " tracers exceed settings.maxTracers = " + std::to_string(set.maxTracers));
    if (!t.emitters.items.empty() && !t.vortons.HasAges()) return Bad("emitters without age channels");
    std::uint32_t last = 0;
    for (const detail::EmitterState& e : t.emitters.items) {
        if (e.id <= last || e.id >= t.emitters.nextId) return Bad("emitter ids out of order");
        last = e.id;
        st = Validate(e.desc);
        if (!st.ok()) return Bad("emitter " + std::to_string(e.id) + ": " + st.message);
        if (!(e.carry >= 0.0 && e.carry < 1.0)) return Bad("emitter " + std::to_string(e.id) + " carry " + Num(e.carry));
    }
    last = 0;
    for (const BodyInfo& b : t.bodies) {
        if (b.handle.id <= last || (t.nextBodyId != 0 && b.handle.id >= t.nextBodyId)) return Bad("body ids out of order");
        last = b.handle.id;
        st = Validate(b.desc);
        if (!st.ok()) return Bad("body " + std::to_string(b.handle.id) + ": " + st.message);
    }
    if (!(std::isfinite(t.time) && std::isfinite(t.tracerVolumeAuto) && std::isfinite(t.velocity.coreLength)))
        return Bad("non-finite clock or scalar");
    const std::string item = detail::FirstNonFiniteItem(t, detail::kCheckAll);
    if (!item.empty()) return Bad("non-finite " + item);
    return {};
}

template <class T>
void CopyInto(std::vector<T>& dst, const std::vector<T>& src) {
    dst.assign(src.begin(), src.end());  // keeps the capacity (and the address) when it fits
}
template <class T>
void ReserveFor(std::vector<T>& dst, const std::vector<T>& src) {
    if (dst.capacity() < src.size()) dst.reserve(src.size());
}

// Applies op(dst, src) to the arrays of the state besides the particle sets: emitters and bodies.
template <class Op>
void ForEachArray(Simulation::Impl& d, const Simulation::Impl& t, Op&& op) {
    op(d.emitters.items, t.emitters.items);
    op(d.bodies, t.bodies);
}

}  // namespace

Status Simulation::SaveSnapshot(std::vector<std::uint8_t>* out) const {
    const Impl& s = *mImpl;
    if (!out) return Status::Invalid("snapshot: null output buffer");
    if (!s.failed.ok())
        return {s.failed.code, "snapshot: the state is unusable (" + s.failed.message + "); nothing to save"};
    Writer w;
    w.out.assign(kHeaderSize, 0);
    const std::vector<Field> fields = SettingsFields(s.settings);
    w.U32(std::uint32_t(fields.size()));
    for (const Field& f : fields) w.U64(f.bits);
    StateFields(w, s);
    // Header.
    Writer h;
    for (char c : kMagic) h.U8(std::uint8_t(c));
    h.U32(kSnapshotVersion);
    h.U32(std::uint32_t(kHeaderSize));
    const std::string layout = LayoutDescription(s.settings);
    h.U64(Fnv(reinterpret_cast<const std::uint8_t*>(layout.data()), layout.size()));
    h.U64(SettingsHash(s.settings));
    h.U64(w.out.size() - kHeaderSize);
    const std::uint64_t sum = Fnv(w.out.data() + kHeaderSize, w.out.size() - kHeaderSize, Fnv(h.out.data(), h.out.size()));
    h.U64(sum);
    std::memcpy(w.out.data(), h.out.data(), kHeaderSize);
    *out = std::move(w.out);
    return {};
}

Status Simulation::RestoreSnapshot(const std::uint8_t* data, std::size_t size) {
    Impl& s = *mImpl;
    if (!data && size > 0) return Bad("null data");
    if (size < kHeaderSize)
        return Bad("truncated (" + std::to_string(size) + " bytes, the header alone is " + std::to_string(kHeaderSize) + ")");
    if (std::memcmp(data, kMagic, 8) != 0) return Bad("bad magic (not a Vorton snapshot)");
    Reader hr(data + 8, kHeaderSize - 8);
    std::uint32_t version, headerSize;
    std::uint64_t layoutHash, settingsHash, payloadSize, checksum;
    hr.U32(version);
    hr.U32(headerSize);
    hr.U64(layoutHash);
    hr.U64(settingsHash);
    hr.U64(payloadSize);
    hr.U64(checksum);
    if (version != kSnapshotVersion)
        return Bad("version " + std::to_string(version) + " is not supported (this build reads version " +
                   std::to_string(kSnapshotVersion) + ")");
    if (headerSize != kHeaderSize) return Bad("header size " + std::to_string(headerSize));
    const std::string layout = LayoutDescription(s.settings);
    if (layoutHash != Fnv(reinterpret_cast<const std::uint8_t*>(layout.data()), layout.size()))
        return Bad("layout differs from this build's (saved by another version of the library)");
    if (payloadSize != size - kHeaderSize)
        return Bad((payloadSize > size - kHeaderSize ? "truncated (" : "trailing bytes (") + std::to_string(size) +
                   " bytes, expected " + Num(double(payloadSize) + kHeaderSize) + ")");
    if (checksum != Fnv(data + kHeaderSize, size - kHeaderSize, Fnv(data, kHeaderSize - 8)))
        return Bad("checksum mismatch (the file is corrupted)");

    // Settings compatibility, naming the first differing field.
    Reader r(data + kHeaderSize, size - kHeaderSize);
    const std::vector<Field> mine = SettingsFields(s.settings);
    std::uint32_t count;
    r.U32(count);
    if (!r.ok || count != mine.size()) return Bad("settings field count differs");
    for (const Field& f : mine) {
        std::uint64_t bits;
        r.U64(bits);
        if (r.ok && bits != f.bits) {
            double theirs = double(std::int64_t(bits));
            if (f.isFloat) {
                float v;
                const std::uint32_t b = std::uint32_t(bits);
                std::memcpy(&v, &b, 4);
                theirs = v;
            }
            return Bad("settings." + f.name + " differs (snapshot " + Num(theirs) + ", simulation " + Num(f.value) +
                       "): restore into a simulation created with the same settings");
        }
    }
    if (settingsHash != SettingsHash(s.settings)) return Bad("settings hash differs");

    // Parse into a scratch state, validate, then commit.
    Impl t;
    t.settings = s.settings;
    t.vortons.Configure(t.settings);
    t.tracers.Configure(t.settings);
    StateFields(r, t);
    if (!r.ok) return Bad("truncated or malformed payload");
    if (r.Remaining() != 0) return Bad("trailing bytes in the payload");
    Status st;
    s.arena->execute([&] { st = ValidateState(t); });  // its finiteness scan runs in parallel
    if (!st.ok()) return st;
    try {
        s.vortons.ReserveFor(t.vortons);
        s.tracers.ReserveFor(t.tracers);
        ForEachArray(s, t, [](auto& d, const auto& src) { ReserveFor(d, src); });
    } catch (const std::bad_alloc&) {
        return {StatusCode::CapacityReached, "snapshot: out of memory for " + std::to_string(t.vortons.Count()) + " vortons and " +
                                                 std::to_string(t.tracers.Count()) + " tracers"};
    }
    // Nothing below can fail.
    s.vortons.AssignFrom(t.vortons);
    s.tracers.AssignFrom(t.tracers);
    ForEachArray(s, t, [](auto& d, const auto& src) { CopyInto(d, src); });
    s.step = t.step;
    s.time = t.time;
    s.remeshState = t.remeshState;
    s.jerk = t.jerk;
    s.emitters.nextId = t.emitters.nextId;
    s.nextBodyId = t.nextBodyId;
    s.tracerVolumeAuto = t.tracerVolumeAuto;
    s.velocity.coreLength = t.velocity.coreLength;
    s.log.times = PhaseTimes{};
    // The tracers' box is not saved (AssignFrom cleared it): the first fit reads the restored tracers.
    s.failed = {};
    return {};
}

Status SaveSnapshotFile(const Simulation& sim, const std::string& path) {
    std::vector<std::uint8_t> data;
    Status st = sim.SaveSnapshot(&data);
    if (!st.ok()) return st;
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) return {StatusCode::IoError, path + ": cannot open for writing"};
        f.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
        f.flush();
        if (!f) {
            std::remove(tmp.c_str());
            return {StatusCode::IoError, path + ": write failed"};
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        return {StatusCode::IoError, path + ": cannot rename " + tmp};
    }
    return {};
}

Status RestoreSnapshotFile(Simulation* sim, const std::string& path) {
    if (!sim) return Status::Invalid("snapshot: null simulation");
    std::ifstream f(path, std::ios::binary);
    if (!f) return {StatusCode::IoError, path + ": cannot open"};
    std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (f.bad()) return {StatusCode::IoError, path + ": read failed"};
    Status st = sim->RestoreSnapshot(data.data(), data.size());
    if (!st.ok()) st.message = path + ": " + st.message;
    return st;
}

}  // namespace vorton
