// SPDX-License-Identifier: MIT
// vorton-demo: runs a scene headless, optionally writes stats, frames and the state hash.
// Exit codes: 0 success, 2 invalid input, 3 the simulation became non-finite.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <inttypes.h>

#include "cli.h"
#include "run.h"

int main(int argc, char** argv) {
    using namespace vorton;
    demo::Options opt;
    Status st = demo::ParseOptions(argc, argv, &opt);
    if (!st.ok()) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    if (opt.help) {
        std::fputs(demo::UsageText(), stdout);
        return 0;
    }
    return demo::Run(opt);
}
