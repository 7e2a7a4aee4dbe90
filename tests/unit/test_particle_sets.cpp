// SPDX-License-Identifier: MIT
// Particle sets (core/particle_set.h, core/particle_sets.h): every channel survives append (emit), stable
// compaction (kill), gather (reorder), replace (remesh) and the snapshot round trip. The tests never name
// a channel: they walk the set's visitor, so a channel added later is covered by construction (and the
// static_assert next to each channel struct refuses a member without its table row).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "scene.h"
#include "simulation/simulation_impl.h"
#include "test_util.h"

using namespace vorton;
using detail::ChannelArrays;
using detail::ChannelInfo;
using detail::ChannelKind;

namespace {

// A value no two (channel, component, particle) share: particle ids stay exact in float below 2^24.
float Tag(int channel, int component, std::size_t id) { return float(id) + 0.25f * component + 1e6f * float(channel + 1); }

Settings AllChannels() {
    Settings s;
    s.heat = true;
    s.combustion = true;
    s.trackJerk = true;
    s.integrator = Integrator::Midpoint;
    return s;
}

// Writes Tag(c, k, id) into every moved channel (state and in-step carry) of a set of n particles.
template <class Set>
void Fill(Set& set, std::size_t n) {
    set.Reset(n);
    set.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState && info.kind != ChannelKind::kCarry) return;
        for (int k = 0; k < a.components; ++k) {
            a.c[k]->resize(n);
            for (std::size_t i = 0; i < n; ++i) (*a.c[k])[i] = Tag(c, k, i);
        }
    });
}

// Every moved channel holds, at index i, the tag of particle ids[i] (state channels; carries when in step).
template <class Set>
void ExpectParticles(const Set& set, const std::vector<std::size_t>& ids, const char* what) {
    ASSERT_EQ(set.Count(), ids.size()) << what;
    set.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState && info.kind != ChannelKind::kCarry) return;
        for (int k = 0; k < a.components; ++k) {
            ASSERT_EQ(a.c[k]->size(), ids.size()) << what << ": " << Set::kKind << " " << info.name;
            for (std::size_t i = 0; i < ids.size(); ++i)
                ASSERT_EQ((*a.c[k])[i], Tag(c, k, ids[i])) << what << ": " << Set::kKind << " " << info.name << " #" << i;
        }
    });
}

template <class Set>
void ChannelOperations() {
    Set set;
    set.Configure(AllChannels());
    set.EnableAges();
    // Every channel is visited once with its table's component count and distinct storage.
    int visited = 0;
    std::set<const void*> storage;
    set.ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
        EXPECT_EQ(c, visited++);
        EXPECT_EQ(a.components, info.components) << info.name;
        for (int k = 0; k < a.components; ++k) EXPECT_TRUE(storage.insert(a.c[k]).second) << info.name;
        // With every physics option on and ages enabled, every channel exists.
        EXPECT_TRUE(set.Has(c)) << info.name;
    });
    EXPECT_EQ(visited, Set::kCount);

    const std::size_t n = 10;
    Fill(set, n);
    std::vector<std::size_t> ids;
    for (std::size_t i = 0; i < n; ++i) ids.push_back(i);
    ExpectParticles(set, ids, "filled");

    // Append (emission): the old particles unchanged, the new ones hold the fill values in every channel.
    set.historyCount = 3;
    const std::size_t base = set.Append(3);
    EXPECT_EQ(base, n);
    EXPECT_EQ(set.historyCount, 0);  // the history refers to other particles now
    set.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState && info.kind != ChannelKind::kCarry) return;
        for (int k = 0; k < a.components; ++k) {
            ASSERT_EQ(a.c[k]->size(), n + 3) << info.name;
            for (std::size_t i = 0; i < n; ++i) ASSERT_EQ((*a.c[k])[i], Tag(c, k, i)) << info.name;
            for (std::size_t i = n; i < n + 3; ++i) ASSERT_EQ((*a.c[k])[i], set.Fill(c)) << info.name;
        }
    });
    // Give the appended particles their tags, then kill (stable compaction): survivors keep their order.
    set.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState && info.kind != ChannelKind::kCarry) return;
        for (int k = 0; k < a.components; ++k)
            for (std::size_t i = n; i < n + 3; ++i) (*a.c[k])[i] = Tag(c, k, i);
    });
    std::vector<std::uint8_t> dead(n + 3, 0);
    ids.clear();
    for (std::size_t i = 0; i < n + 3; ++i) {
        dead[i] = std::uint8_t(i % 3 == 0 || i == n + 2);
        if (!dead[i]) ids.push_back(i);
    }
    set.Compact(dead);
    ExpectParticles(set, ids, "compacted");

    // Gather (reorder, select, duplicate).
    const std::vector<std::uint32_t> order = {5, 0, 0, 7, 2};
    std::vector<std::size_t> gathered;
    for (std::uint32_t o : order) gathered.push_back(ids[o]);
    set.Gather(order);
    ExpectParticles(set, gathered, "gathered");

    // Replace (remeshing): a population built in a second set of the same layout is swapped in; the old
    // one is left in the builder (its storage is reused at the next replacement).
    Set next;
    set.MakeReplacement(next, 4);
    EXPECT_TRUE(next.SameLayout(set));
    EXPECT_EQ(next.Count(), 4u);
    next.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState) return;
        for (int k = 0; k < a.components; ++k) {
            for (float x : *a.c[k]) {
                ASSERT_EQ(x, next.Fill(c)) << info.name;
            }
        }
    });
    Fill(next, 4);
    set.historyCount = 2;
    set.Replace(next);
    ExpectParticles(set, {0, 1, 2, 3}, "replaced");
    ExpectParticles(next, gathered, "previous population");
    EXPECT_EQ(set.historyCount, 0);

    // An external append (AddVortons) restarts the carries; a state channel absent stays empty.
    set.Append(2, /*external=*/true);
    set.ForEachPresent([&](int, const ChannelInfo& info, ChannelArrays a) {
        const std::size_t expected = info.kind == ChannelKind::kCarry ? 0 : 6;
        if (info.kind == ChannelKind::kCarry || info.kind == ChannelKind::kState) {
            EXPECT_EQ(a.size(), expected) << info.name;
        }
    });
    set.SetPresent(Set::kCount - 1, false);  // the scratch channel (last in both tables)
    EXPECT_FALSE(set.Has(Set::kCount - 1));
}

TEST(ParticleSets, VortonChannelsSurviveAppendKillGatherReplace) { ChannelOperations<detail::VortonSet>(); }
TEST(ParticleSets, TracerChannelsSurviveAppendKillGatherReplace) { ChannelOperations<detail::TracerSet>(); }

// Only the channels a scene enables exist (SPEC §1), and Reserve gives capacity to exactly those, plus the
// ages an emitter may enable later (so an emitter added after creation does not reallocate in a step).
TEST(ParticleSets, PresenceFollowsTheSettingsAndReserveCoversIt) {
    detail::VortonSet v;
    Settings plain;
    plain.trackJerk = false;
    plain.integrator = Integrator::Euler;  // the defaults' vorton-midpoint has its predictor scratch
    v.Configure(plain);
    v.Reserve(64);
    v.ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
        const bool always = c == v.kPosition || c == v.kVelocity || c == v.kVorticity || c == v.kRadius;
        EXPECT_EQ(v.Has(c), always) << info.name;
        for (int k = 0; k < a.components; ++k) EXPECT_EQ(a.c[k]->capacity() >= 64, always) << info.name;
    });
    const float* before = v.pos.x.data();
    v.EnableAges();
    EXPECT_GE(v.age.capacity(), 64u);  // the reserved capacity, not the count
    v.Append(64);
    EXPECT_EQ(v.pos.x.data(), before);  // below the reserved capacity nothing moves
}

// Through the simulation: emitters emit and kill every step (flow past a ball: emitters with a maximum
// age, a body, sub-steps) and a combustion scene with emitters (heat, fuel, flame, tracer scalars); every
// present channel always has one value per particle, and a snapshot restores every saved channel bit for
// bit (the visitor, so a new channel is included).
template <class Set>
void ExpectSameChannels(const Set& a, const Set& b, const std::string& scene) {
    ASSERT_EQ(a.Count(), b.Count()) << scene;
    a.ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays x) {
        if (info.kind == ChannelKind::kScratch) return;
        const ChannelArrays y = b.Arrays(c);
        EXPECT_EQ(a.Has(c), b.Has(c)) << scene << ": " << Set::kKind << " " << info.name;
        for (int k = 0; k < x.components; ++k) {
            ASSERT_EQ(x.c[k]->size(), y.c[k]->size()) << scene << ": " << Set::kKind << " " << info.name;
            if (x.c[k]->empty()) continue;  // memcmp on the null data of an empty vector is undefined (UBSan)
            EXPECT_EQ(0, std::memcmp(x.c[k]->data(), y.c[k]->data(), 4 * x.c[k]->size()))
                << scene << ": " << Set::kKind << " " << info.name;
        }
    });
    EXPECT_EQ(a.historyCount, b.historyCount) << scene;
}

template <class Set>
void ExpectConsistent(const Set& set, const std::string& where) {
    set.ForEachChannel([&](int c, const ChannelInfo& info, ChannelArrays a) {
        if (info.kind != ChannelKind::kState) return;
        for (int k = 0; k < a.components; ++k)
            ASSERT_EQ(a.c[k]->size(), set.Has(c) ? set.Count() : 0u) << where << ": " << Set::kKind << " " << info.name;
    });
}

TEST(ParticleSets, EveryChannelSurvivesEmitKillAndSnapshot) {
    for (const char* name : {"flow-past-ball", "candle"}) {
        io::Scene scene;
        ASSERT_TRUE(io::LoadScene(name, &scene).ok());
        scene.settings.threads = 2;
        // Short lives, so that particles die within the run (the scenes' own live for seconds).
        for (EmitterDesc& e : scene.emitters) e.maxAge = 0.2f;
        Status st;
        auto sim = io::CreateSimulation(scene, 300, 600, &st);
        ASSERT_TRUE(sim) << st.message;
        bool emitted = false, killed = false;
        for (int i = 0; i < 40; ++i) {
            const std::size_t before = sim->VortonCount() + sim->TracerCount();
            // A particle with a lifetime that this step's dt reaches dies in it.
            auto dies = [&](const auto& set) {
                for (std::size_t p = 0; p < set.age.size(); ++p)
                    if (set.lifetime[p] > 0.0f && set.age[p] + scene.dt >= set.lifetime[p]) return true;
                return false;
            };
            killed = killed || dies(sim->GetImpl().vortons) || dies(sim->GetImpl().tracers);
            ASSERT_TRUE(sim->Step(scene.dt).ok()) << name;
            emitted = emitted || sim->VortonCount() + sim->TracerCount() > before;
            ExpectConsistent(sim->GetImpl().vortons, std::string(name) + " step " + std::to_string(i));
            ExpectConsistent(sim->GetImpl().tracers, std::string(name) + " step " + std::to_string(i));
        }
        EXPECT_TRUE(emitted && killed) << name << ": the emitters must have emitted and particles died";
        std::vector<std::uint8_t> data;
        ASSERT_TRUE(sim->SaveSnapshot(&data).ok());
        auto copy = io::CreateSimulation(scene, 300, 600, &st);
        ASSERT_TRUE(copy);
        st = copy->RestoreSnapshot(data.data(), data.size());
        ASSERT_TRUE(st.ok()) << st.message;
        ExpectSameChannels(sim->GetImpl().vortons, copy->GetImpl().vortons, name);
        ExpectSameChannels(sim->GetImpl().tracers, copy->GetImpl().tracers, name);
        EXPECT_EQ(sim->StateHash(), copy->StateHash()) << name;
    }
}

}  // namespace
