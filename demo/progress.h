// SPDX-License-Identifier: MIT
// Progress on stderr: a bar (step, steps/s, ETA) on a terminal, one summary line otherwise.
#pragma once

#include <chrono>

namespace vorton::demo {

class Progress {
public:
    Progress(int total, bool quiet);
    void Update(int done);
    void Finish();

private:
    int mTotal, mDone = 0;
    bool mQuiet, mTty, mFinished = false;
    std::chrono::steady_clock::time_point mStart, mLastDraw;
};

}  // namespace vorton::demo
