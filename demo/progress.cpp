// SPDX-License-Identifier: MIT
#include "progress.h"

#include <cstdio>
#include <unistd.h>

namespace vorton::demo {

Progress::Progress(int total, bool quiet)
    : mTotal(total), mQuiet(quiet), mTty(isatty(2) != 0), mStart(std::chrono::steady_clock::now()), mLastDraw(mStart) {}

void Progress::Update(int done) {
    mDone = done;
    if (mQuiet || !mTty) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < mTotal && now - mLastDraw < std::chrono::milliseconds(100)) return;
    mLastDraw = now;
    const double s = std::chrono::duration<double>(now - mStart).count();
    const double rate = s > 0 ? done / s : 0;
    const double eta = rate > 0 ? (mTotal - done) / rate : 0;
    const int width = 30, filled = mTotal ? width * done / mTotal : width;
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[width] = 0;
    std::fprintf(stderr, "\r[%s] step %d/%d  %.1f steps/s  ETA %.0f s ", bar, done, mTotal, rate, eta);
    std::fflush(stderr);
}

void Progress::Finish() {
    if (mFinished || mQuiet) return;
    mFinished = true;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
    if (mTty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "vorton-demo: %d steps in %.2f s (%.1f steps/s)\n", mDone, s, s > 0 ? mDone / s : 0.0);
}

}  // namespace vorton::demo
