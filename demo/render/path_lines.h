// SPDX-License-Identifier: MIT
// Ring buffer of recent positions for a deterministic subset of particles, drawn as fading path
// lines (streak pictures of where fluid parcels have been). Pure CPU: SceneRenderer does the GL.
#pragma once

#include <cstdint>
#include <vector>

namespace vorton::render {

class PathLines {
public:
    /// Tracks up to `trackedCount` particles (>= 1) and remembers the last `length` (>= 2) frames.
    explicit PathLines(int trackedCount = 64, int length = 32);

    /// Forgets all history and the chosen subset (the next Push chooses again).
    void Reset();

    /// Appends one frame. `count` particles with SoA coordinates x[i], y[i], z[i]; if any pointer is
    /// null the frame counts as empty. Non-finite coordinates are stored as "absent" samples.
    ///
    /// Subset rule (deterministic, no randomness): slot j tracks particle index j * stride, where the
    /// stride is fixed at the first non-empty Push as max(1, count / trackedCount). Slots whose index
    /// is >= count are absent for that frame, so a growing particle set (emitters) fills slots in as
    /// particles appear. History is reset and the stride re-chosen when
    ///   * count decreases (particles were removed, so indices may now name different particles), or
    ///   * count / trackedCount reaches 2 * stride (the subset became much sparser than intended).
    void Push(int count, const float* x, const float* y, const float* z);

    int Capacity() const { return length_; }                      ///< Max frames remembered.
    int Size() const { return size_; }                            ///< Frames currently remembered.
    int Slots() const { return tracked_; }                        ///< Number of slots (trackedCount).
    int Stride() const { return stride_; }                        ///< 0 until the first non-empty Push.
    int ParticleIndex(int slot) const { return slot * stride_; }  ///< Particle tracked by a slot.

    /// Position of `slot` `age` frames ago (0 = newest). Returns false if out of range or absent.
    bool Sample(int slot, int age, float out[3]) const;

private:
    int tracked_;
    int length_;
    int stride_ = 0;
    int lastCount_ = 0;
    int head_ = -1;  // Ring index of the newest frame.
    int size_ = 0;
    std::vector<float> pos_;      // [length][tracked][3]
    std::vector<uint8_t> valid_;  // [length][tracked]
};

}  // namespace vorton::render
