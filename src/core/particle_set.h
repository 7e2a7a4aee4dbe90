// SPDX-License-Identifier: MIT
// Particle sets (docs/architecture.md "Particle sets"): one type per particle kind owns every per-particle
// channel, and appending, killing (stable compaction), reordering (gather), replacing the population
// (remeshing), reserving, snapshotting and hashing go through it, so no stage lists channels by hand and a
// new channel cannot be forgotten (Box2D v3's solver sets, Jolt's BodyManager).
//
// A kind is a struct of channel members (Vec3Array or std::vector<float>) with a table describing them in
// member order (ChannelInfo); ParticleSet<Channels> adds which channels exist (per the scene's physics: SPEC
// §1 "only the channels a scene enables exist"), their fill values and the operations. A static_assert
// next to each kind checks that the table covers every member (particle_sets.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/arrays.h"

namespace vorton::detail {

/// What the operations of a set do with a channel.
enum class ChannelKind : std::uint8_t {
    /// Part of each particle: append gives new particles the fill value, kill compacts it stably, gather
    /// and replace move it; saved by snapshots.
    kState,
    /// A stage's per-particle carry (the heat PSE's rounding residual): kept in step while its length equals
    /// the count (fill for new particles), emptied otherwise and by an external append (the stage then
    /// restarts it from zero); saved with any length.
    kCarry,
    /// Positions of earlier steps (the jerk history): never moved; any change of the population restarts
    /// the history (historyCount = 0) and the owning stage refills it; saved.
    kHistory,
    /// Stage scratch (the midpoint predictor): only reserved; never moved, saved or hashed.
    kScratch,
};

/// What a replaced population (Replace, the remeshing stage) holds in a channel.
enum class RemeshPolicy : std::uint8_t {
    kWrite,    ///< The replacing stage must write it (position, vorticity, radius, temperature, fuel, flame).
    kFill,     ///< Fill value unless the stage writes it (velocity 0 until the next evaluation; age 0, lifetime 0).
    kRestart,  ///< Restarted (carry emptied, history count 0).
    kNone,     ///< Scratch: untouched.
};

/// Description of one channel, in member order.
struct ChannelInfo {
    const char* name;     ///< "position": messages say "<kind> <name>", the snapshot layout lists it.
    int components;       ///< 1 (std::vector<float>) or 3 (Vec3Array: x, y, z).
    ChannelKind kind;
    bool hashed;          ///< In the state hash (per particle in id order, channels in table order).
    unsigned check;       ///< CheckGroup of the finiteness checks (core/finite.h), 0 = not checked.
    RemeshPolicy remesh;
};

/// Number of float arrays a table describes (for the coverage static_assert of each kind).
template <std::size_t N>
constexpr std::size_t FloatArrays(const ChannelInfo (&table)[N]) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < N; ++i) n += std::size_t(table[i].components);
    return n;
}

/// The float arrays of one channel (c[1], c[2] null for a scalar channel).
struct ChannelArrays {
    std::vector<float>* c[3] = {nullptr, nullptr, nullptr};
    int components = 0;
    void Add(std::vector<float>& v) { c[components++] = &v; }
    void Add(Vec3Array& v) {
        Add(v.x);
        Add(v.y);
        Add(v.z);
    }
    std::size_t size() const { return c[0]->size(); }
};

/// Box of all positions of a set as the last stage that moved every particle wrote them (lo xyz, hi xyz),
/// valid until anything else moves, adds or removes a particle (every operation of the set clears it; so
/// must a stage that moves particles, e.g. the bodies); the grid fits use it instead of reading the
/// positions again (as often as they fit: a fit does not move them).
struct PositionBox {
    bool valid = false;
    float box[6] = {};
};

/// Channels: a struct of channel members with `static constexpr ChannelInfo kInfo[]`, an enum of channel ids
/// with kCount, and `template <class F> void Members(F&& f)` calling f(member) in table order. Channel 0 is
/// the position (its length is the particle count).
template <class Channels>
class ParticleSet : public Channels {
public:
    static constexpr int kCount = int(Channels::kCount);
    static_assert(sizeof(Channels::kInfo) / sizeof(ChannelInfo) == std::size_t(Channels::kCount),
                  "one ChannelInfo per channel id");

    static const ChannelInfo& Info(int c) { return Channels::kInfo[c]; }

    /// Valid steps in the history channels (0..number of history channels); 0 after any population change.
    int historyCount = 0;
    /// Box of the positions (tracers: written by their advection, core/particle_set.h PositionBox).
    PositionBox box;

    std::size_t Count() const { return Channels::pos.size(); }
    bool Has(int c) const { return (mPresent >> c) & 1u; }
    float Fill(int c) const { return mFill[c]; }

    /// The float arrays of channel c.
    ChannelArrays Arrays(int c) {
        ChannelArrays out;
        int k = 0;
        Channels::Members([&](auto& m) {
            if (k++ == c) out.Add(m);
        });
        return out;
    }
    ChannelArrays Arrays(int c) const { return const_cast<ParticleSet*>(this)->Arrays(c); }

    /// f(id, info, arrays) for every channel in table order, present or not (an absent one is empty).
    template <class F>
    void ForEachChannel(F&& f) {
        int k = 0;
        Channels::Members([&](auto& m) {
            ChannelArrays a;
            a.Add(m);
            f(k, Channels::kInfo[k], a);
            ++k;
        });
    }
    template <class F>
    void ForEachChannel(F&& f) const {
        const_cast<ParticleSet*>(this)->ForEachChannel(std::forward<F>(f));
    }

    /// Declares channel c present (or absent: emptied) with the value new particles get. A channel made
    /// present later (ages, when the first emitter is added) is filled for the existing particles.
    void SetPresent(int c, bool on, float fill = 0.0f) {
        mFill[c] = fill;
        if (on == Has(c)) return;
        mPresent = on ? mPresent | (1u << c) : mPresent & ~(1u << c);
        const ChannelInfo& info = Info(c);
        ChannelArrays a = Arrays(c);
        for (int k = 0; k < a.components; ++k) {
            if (!on) {
                a.c[k]->clear();
                continue;
            }
            a.c[k]->reserve(mReserved);  // the capacity Reserve gave the others (spans must not move later)
            if (info.kind == ChannelKind::kState) a.c[k]->assign(Count(), fill);
        }
    }
    /// Presence and fills of another set of the same kind (a replacement or a parsed snapshot).
    void CopyLayout(const ParticleSet& o) {
        mPresent = o.mPresent;
        for (int c = 0; c < kCount; ++c) mFill[c] = o.mFill[c];
    }
    bool SameLayout(const ParticleSet& o) const { return mPresent == o.mPresent; }

    /// Capacity for the saved channels of `src` (a parsed snapshot): its lengths, and the reserved capacity
    /// for the channels present in src. Changes no value (a later failure leaves the set as it was).
    void ReserveFor(const ParticleSet& src) {
        ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
            if (info.kind == ChannelKind::kScratch) return;
            const ChannelArrays b = src.Arrays(c);
            for (int k = 0; k < a.components; ++k) {
                const std::size_t need = std::max(b.c[k]->size(), src.Has(c) ? mReserved : 0);
                if (a.c[k]->capacity() < need) a.c[k]->reserve(need);
            }
        });
    }
    /// Every saved channel, the presence and the history count of `src` (into the existing storage: a
    /// capacity from ReserveFor keeps its addresses); scratch untouched.
    void AssignFrom(const ParticleSet& src) {
        ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
            if (info.kind == ChannelKind::kScratch) return;
            const ChannelArrays b = src.Arrays(c);
            for (int k = 0; k < a.components; ++k) a.c[k]->assign(b.c[k]->begin(), b.c[k]->end());
        });
        CopyLayout(src);
        historyCount = src.historyCount;
        box.valid = false;
    }

    /// Capacity for n particles in every present channel (scratch and history included) and in the gather
    /// buffer, so that no append, kill or gather below n reallocates (nor moves a span over a channel).
    void Reserve(std::size_t n) {
        mReserved = n;
        ForEachPresent([&](int, const ChannelInfo&, ChannelArrays a) {
            for (int k = 0; k < a.components; ++k) a.c[k]->reserve(n);
        });
        mGather.reserve(n);
    }

    /// Appends k particles with the fill values; returns the index of the first (the caller writes the
    /// channels it knows). `external`: the particles come from outside the step (AddVortons), which restarts
    /// the carries (as the stages always did).
    std::size_t Append(std::size_t k, bool external = false) {
        const std::size_t n = Count();
        if (k == 0) return n;
        box.valid = false;
        ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
            for (int j = 0; j < a.components; ++j) {
                std::vector<float>& v = *a.c[j];
                if (info.kind == ChannelKind::kState) v.resize(n + k, mFill[c]);
                if (info.kind == ChannelKind::kCarry) {
                    if (!external && !v.empty() && v.size() == n)
                        v.resize(n + k, mFill[c]);
                    else
                        v.clear();
                }
            }
        });
        historyCount = 0;
        return n;
    }

    /// Every present state channel holds m particles with the fill values (a population being built); the
    /// carries are emptied (restart), the history restarts.
    void Reset(std::size_t m) {
        box.valid = false;
        ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
            for (int j = 0; j < a.components; ++j) {
                if (info.kind == ChannelKind::kState) a.c[j]->assign(m, mFill[c]);
                if (info.kind == ChannelKind::kCarry) a.c[j]->clear();
            }
        });
        historyCount = 0;
    }

    /// Removes the particles with dead[i] != 0 (dead.size() == Count()), keeping the order of the others.
    void Compact(const std::vector<std::uint8_t>& dead) {
        box.valid = false;
        const std::size_t n = Count();
        ForEachPresent([&](int, const ChannelInfo& info, ChannelArrays a) {
            for (int j = 0; j < a.components; ++j) {
                std::vector<float>& v = *a.c[j];
                if (info.kind == ChannelKind::kState || (info.kind == ChannelKind::kCarry && v.size() == n))
                    CompactVector(v, dead);
                else if (info.kind == ChannelKind::kCarry)
                    v.clear();
            }
        });
        historyCount = 0;
    }

    /// The population becomes old[order[0]], old[order[1]], ... (a reordering, a selection, duplicates
    /// allowed): every state channel and an in-step carry are gathered; the history restarts.
    void Gather(const std::vector<std::uint32_t>& order) {
        box.valid = false;
        const std::size_t n = Count(), m = order.size();
        ForEachPresent([&](int, const ChannelInfo& info, ChannelArrays a) {
            for (int j = 0; j < a.components; ++j) {
                std::vector<float>& v = *a.c[j];
                if (info.kind == ChannelKind::kState || (info.kind == ChannelKind::kCarry && v.size() == n)) {
                    mGather.resize(m);
                    for (std::size_t i = 0; i < m; ++i) mGather[i] = v[order[i]];
                    v.swap(mGather);  // capacities circulate: no allocation below the reserved size
                } else if (info.kind == ChannelKind::kCarry) {
                    v.clear();
                }
            }
        });
        historyCount = 0;
    }

    /// Prepares `next` (a set the replacing stage keeps across replacements) to become this set's population
    /// of m particles: the same channels and fill values, this set's reserved capacity in the channels a
    /// replacement carries (allocates the first time only), every channel at its fill value. The stage then
    /// writes the channels whose Info(c).remesh is kWrite (and any other it knows) and calls Replace(next).
    void MakeReplacement(ParticleSet& next, std::size_t m) const {
        next.CopyLayout(*this);
        next.ForEachPresent([&](int, const ChannelInfo& info, ChannelArrays a) {
            if (info.kind != ChannelKind::kState && info.kind != ChannelKind::kCarry) return;
            for (int k = 0; k < a.components; ++k)
                if (a.c[k]->capacity() < std::max(mReserved, m)) a.c[k]->reserve(std::max(mReserved, m));
        });
        next.Reset(m);
    }

    /// Takes the population of `next` (same layout, e.g. built with CopyLayout + Reset + writes): every
    /// state channel and an in-step carry of `next` are taken, other carries emptied, the history restarts,
    /// scratch untouched. Swapped in, so that `next` keeps the old population's storage and a stage that owns
    /// it reuses the capacity at its next replacement (no allocation in steady state); copied instead when
    /// the set has a reserved capacity (Settings::maxVortons), whose arrays, and the spans over them, must
    /// never move.
    void Replace(ParticleSet& next) {
        box.valid = false;
        const std::size_t m = next.Count();
        ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
            const ChannelArrays b = next.Arrays(c);
            for (int j = 0; j < a.components; ++j) {
                if (info.kind == ChannelKind::kState || (info.kind == ChannelKind::kCarry && b.c[j]->size() == m)) {
                    if (mReserved > 0 && a.c[j]->capacity() >= m)
                        a.c[j]->assign(b.c[j]->begin(), b.c[j]->end());
                    else
                        a.c[j]->swap(*b.c[j]);
                } else if (info.kind == ChannelKind::kCarry) {
                    a.c[j]->clear();
                }
            }
        });
        historyCount = 0;
        next.historyCount = 0;
    }

    /// f(id, info, arrays) for the present channels.
    template <class F>
    void ForEachPresent(F&& f) {
        ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
            if (Has(c)) f(c, info, a);
        });
    }

    template <class F>
    void ForEachPresent(F&& f) const {
        const_cast<ParticleSet*>(this)->ForEachPresent(std::forward<F>(f));
    }

    /// Stable in-place compaction by runs of survivors (the oldest particles die first and sit at the
    /// front, so the survivors form long runs: one block move each instead of a branch per element).
    static void CompactVector(std::vector<float>& v, const std::vector<std::uint8_t>& dead) {
        if (v.empty()) return;
        const std::size_t n = dead.size();
        std::size_t w = 0, i = 0;
        while (i < n) {
            while (i < n && dead[i]) ++i;
            const std::size_t start = i;
            while (i < n && !dead[i]) ++i;
            if (start != w)
                std::copy(v.begin() + std::ptrdiff_t(start), v.begin() + std::ptrdiff_t(i),
                          v.begin() + std::ptrdiff_t(w));
            w += i - start;
        }
        v.resize(w);
    }

private:
    std::uint32_t mPresent = 0;
    std::size_t mReserved = 0;  ///< Last Reserve (channels made present later get it too).
    float mFill[kCount] = {};
    std::vector<float> mGather;  ///< Scratch of Gather.
};

}  // namespace vorton::detail
