// SPDX-License-Identifier: MIT
// vorton-demo: runs a scene headless, optionally writes stats, frames, a video and the state hash.
// Exit codes: 0 success, 2 invalid input, 3 the simulation became non-finite.
#include <algorithm>
#include <cstdio>

#include "cli.h"
#include "run.h"

namespace {

using namespace vorton;

int PrintVersion() {
    const BuildInfo b = GetBuildInfo();
    std::printf("vorton-demo %s\n", b.version);
    std::printf("library:    vorton %s, %s build\n", b.version, b.buildType);
    std::printf("compiler:   %s\n", b.compiler);
    std::printf("kernels:    %s (target_clones avx512f/avx2/default, chosen for this CPU at load time)\n", b.kernelIsa);
    return 0;
}

int ListScenes() {
    const std::vector<std::string> names = io::BuiltinScenes();
    std::size_t width = 0;
    for (const std::string& n : names) width = std::max(width, n.size());
    int bad = 0;
    for (const std::string& n : names) {
        io::Scene scene;
        const Status st = io::LoadScene(n, &scene);
        const std::string text = st.ok() ? scene.description : "(cannot load: " + st.message + ")";
        bad += st.ok() ? 0 : 1;
        std::printf("%-*s  %s\n", int(width), n.c_str(), text.c_str());
    }
    std::printf("(%zu scenes in %s; run one with --scene NAME)\n", names.size(), io::SceneDirectory().c_str());
    return bad ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    demo::Options opt;
    Status st = demo::ParseOptions(argc, argv, &opt);
    if (!st.ok()) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    switch (opt.info) {
        case demo::Options::Info::Help: std::fputs(demo::UsageText().c_str(), stdout); return 0;
        case demo::Options::Info::Version: return PrintVersion();
        case demo::Options::Info::ListScenes: return ListScenes();
        case demo::Options::Info::None: break;
    }
    return demo::Run(opt);
}
