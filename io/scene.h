// SPDX-License-Identifier: MIT
// JSON scene files (docs/scene-format.md). Shared by the demo, the tests and the benchmark so that one
// scene gives one hash everywhere. Errors name the JSON path and the bad value.
#pragma once

#include <string>
#include <vector>

#include "vorton/vorton.h"

namespace vorton::io {

/// One vorton distribution of a scene, kept as a description so counts can be overridden (--vortons).
struct VortonDistribution {
    enum class Type { Ring, Single, GaussianBlob, NoiseBox, Sheet, Tube } type = Type::Ring;
    RingDesc ring;
    GaussianBlobDesc blob;
    NoiseBoxDesc noise;
    SheetDesc sheet;
    TubeDesc tube;
    std::vector<VortonDesc> singles;
};

struct TracerDistribution {
    Vec3 min{-1, -1, -1}, max{1, 1, 1};
    int count = 0;
};

struct Scene {
    std::string name = "scene";
    std::string description;  ///< One line on what the scene shows ("description"; vorton-demo --list-scenes).
    Settings settings;
    float dt = 1.0f / 30.0f;  ///< Step in s.
    int steps = 300;          ///< Default run length.
    /// "core_accounting" (simulation: true, false or "auto", the default): Gaussian ring and tube cores are
    /// sampled narrower by the kernel core of the first step, so the flow has the core the scene names
    /// (RingDesc::accountCore). Auto: when the scene remeshes (Settings::remeshInterval > 0), which keeps
    /// the narrower samples regular; without remeshing they disorder sooner (the midpoint rule's thin ring
    /// and leapfrog diverged within 6 s, docs/robustness.md).
    enum class CoreAccounting { Auto, On, Off };
    CoreAccounting coreAccounting = CoreAccounting::Auto;
    bool AccountsCores() const {
        return coreAccounting == CoreAccounting::On ||
               (coreAccounting == CoreAccounting::Auto && settings.remeshInterval > 0);
    }
    std::vector<VortonDistribution> vortons;
    std::vector<TracerDistribution> tracers;
    std::vector<EmitterDesc> emitters;  ///< Added to the simulation in file order ("emitters").
    std::vector<BodyDesc> bodies;       ///< Rigid bodies ("bodies"), added in file order (ids 1, 2, ...).
};

/// Parses scene JSON text; `source` names the text in messages (a file name).
Status ParseScene(const std::string& text, const std::string& source, Scene* out);
/// Loads a file, or a built-in name ("ring" -> <scene dir>/ring.json).
Status LoadScene(const std::string& nameOrPath, Scene* out);
/// Directory of the built-in scenes (VORTON_SCENE_DIR, overridable with the env var VORTON_SCENES).
std::string SceneDirectory();
/// Names of the built-in scenes (files in the scene directory), sorted.
std::vector<std::string> BuiltinScenes();

/// Generates the particles. vortonCount / tracerCount > 0 rescale the distributions' counts so that the
/// totals are about that number (single vortons are kept as they are).
Status BuildParticles(const Scene& scene, long vortonCount, long tracerCount, std::vector<VortonDesc>* vortons,
                      std::vector<Vec3>* tracers);

/// True when the scene has a Gaussian-profile ring or tube (what Scene::coreAccounting acts on).
bool HasGaussianCore(const Scene& scene);

/// Convenience: create a simulation from a scene (settings + particles + emitters + bodies; emitter rates
/// are not rescaled by vortonCount / tracerCount). With bodies and Settings::tracerVolume 0, the tracer
/// volume is set to the total volume of the tracer boxes over the tracer count. With Scene::coreAccounting
/// the particles are built twice: the first build gives the kernel core (Simulation::KernelCoreLength, no
/// simulation created) the Gaussian rings and tubes of the second account for (same lattice, same core).
std::unique_ptr<Simulation> CreateSimulation(const Scene& scene, long vortonCount, long tracerCount, Status* status,
                                             tbb::task_arena* hostArena = nullptr);

}  // namespace vorton::io
