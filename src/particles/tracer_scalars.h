// SPDX-License-Identifier: MIT
// Tracer scalars for rendering (SPEC §6 last line): temperature, fuel, flame and smoke carried by the
// vortons are splatted to a grid and interpolated at the tracers once per step. Exists only when the
// scene has the channels (heat: temperature; combustion: fuel, flame, smoke).
#pragma once

#include <cstddef>
#include <vector>

#include "core/particle_sets.h"
#include "core/timer.h"
#include "grid/uniform_grid.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Scratch of the sampling: the grid fitted around the vortons and the node fields (kept across steps so
/// that a step allocates nothing after warm-up).
struct TracerScalarGrid {
    static constexpr int kMaxChannels = 5;  ///< volume, temperature excess, fuel, flame, smoke.
    UniformGrid grid;
    std::vector<float> node[kMaxChannels];
    std::vector<float> values[kMaxChannels];  ///< Per-vorton splat values (V * scalar).
    PackedField packed;                       ///< Normalised node values of channels 1..4, packed per node.
    SlabBins bins;  ///< The vortons by z-slab for the even/odd splat.
};

/// True when the settings enable any tracer scalar channel.
bool HasTracerScalars(const Settings& s);

/// Splats the vorton scalars and samples them at every tracer into the tracers' scalar channels (sized to
/// the tracer count; ambient values, the fills, for tracers added since). A no-op when no channel exists.
/// Deterministic for any thread count (even/odd z-slab splat). Adds kCheckScalars to log.verifiedFinite
/// when every value written is finite.
void SampleTracerScalars(const Settings& settings, const VortonSet& vortons, TracerSet& tracers,
                         TracerScalarGrid& g, StageLog& log);

}  // namespace vorton::detail
