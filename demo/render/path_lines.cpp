// SPDX-License-Identifier: MIT
#include "path_lines.h"

#include <algorithm>
#include <cmath>

namespace vorton::render {

PathLines::PathLines(int trackedCount, int length)
    : tracked_(std::max(1, trackedCount)), length_(std::max(2, length)) {
    pos_.assign(static_cast<size_t>(length_) * tracked_ * 3u, 0.0f);
    valid_.assign(static_cast<size_t>(length_) * tracked_, 0);
}

void PathLines::Reset() {
    stride_ = 0;
    lastCount_ = 0;
    head_ = -1;
    size_ = 0;
    std::fill(valid_.begin(), valid_.end(), uint8_t{0});
}

void PathLines::Push(int count, const float* x, const float* y, const float* z) {
    if (!x || !y || !z || count < 0) count = 0;
    // Removal or a much larger population invalidates the subset: start over (see header).
    if (stride_ > 0 && (count < lastCount_ || count / tracked_ >= 2 * stride_)) Reset();
    if (stride_ == 0 && count > 0) stride_ = std::max(1, count / tracked_);
    lastCount_ = count;

    head_ = (head_ + 1) % length_;
    size_ = std::min(size_ + 1, length_);
    float* p = &pos_[static_cast<size_t>(head_) * tracked_ * 3u];
    uint8_t* v = &valid_[static_cast<size_t>(head_) * tracked_];
    for (int s = 0; s < tracked_; ++s) {
        v[s] = 0;
        if (stride_ == 0) continue;
        const long long idx = static_cast<long long>(s) * stride_;
        if (idx >= count) continue;
        const float px = x[idx], py = y[idx], pz = z[idx];
        if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) continue;
        p[s * 3 + 0] = px;
        p[s * 3 + 1] = py;
        p[s * 3 + 2] = pz;
        v[s] = 1;
    }
}

bool PathLines::Sample(int slot, int age, float out[3]) const {
    if (slot < 0 || slot >= tracked_ || age < 0 || age >= size_) return false;
    const int ring = ((head_ - age) % length_ + length_) % length_;
    if (!valid_[static_cast<size_t>(ring) * tracked_ + slot]) return false;
    const float* p = &pos_[(static_cast<size_t>(ring) * tracked_ + slot) * 3u];
    out[0] = p[0];
    out[1] = p[1];
    out[2] = p[2];
    return true;
}

}  // namespace vorton::render
