// SPDX-License-Identifier: MIT
// vorton-bench soak: every built-in scene (or --scenes a,b,...) for --steps N (default 18 000 = 10 minutes at
// 1/30 s) with vorton-demo's defaults; one CSV line per scene (soak_checks.h defines the measures), then a
// PASS/FAIL line per scene against issue 14's targets. --series DIR writes DIR/<scene>.csv
// (step,time,energy,enstrophy,max_speed,vortons about 2000 times per run) for tools/plot_soak.py.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench_common.h"
#include "soak_checks.h"

namespace vorton::bench {

namespace {

std::vector<std::string> SplitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int RunSoakBench(const BenchArgs& a) {
    const std::vector<std::string> scenes = a.scenes.empty() ? io::BuiltinScenes() : SplitList(a.scenes);
    SoakRun run;
    run.steps = a.steps > 0 ? a.steps : 18000;
    run.threads = a.threads > 0 ? a.threads : 1;
    run.seriesEvery = a.series.empty() ? 0 : std::max(1, run.steps / 2000);
    run.settings = a.set;
    if (!a.series.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(a.series, ec);
        if (!std::filesystem::is_directory(a.series, ec)) {
            std::fprintf(stderr, "vorton-bench: --series %s: not a directory\n", a.series.c_str());
            return 2;
        }
    }
    std::ofstream csv;
    if (!a.csv.empty()) {
        csv.open(a.csv);
        if (!csv) {
            std::fprintf(stderr, "vorton-bench: --csv %s: cannot open for writing\n", a.csv.c_str());
            return 2;
        }
        csv << SoakCsvHeader() << "\n";
    }
    std::printf("# soak: %d steps per scene, %d thread(s), demo defaults (adaptive sub-stepping)%s%s\n%s\n",
                run.steps, run.threads, a.set.empty() ? "" : ", --set ", a.set.c_str(), SoakCsvHeader());
    std::fflush(stdout);
    std::vector<std::string> summary;
    for (const std::string& name : scenes) {
        std::ofstream series;
        if (!a.series.empty()) {
            const std::string path = a.series + "/" + std::filesystem::path(name).stem().string() + ".csv";
            series.open(path);
            if (!series) {
                std::fprintf(stderr, "vorton-bench: --series %s: cannot open for writing\n", path.c_str());
                return 2;
            }
            series << "step,time,energy,enstrophy,max_speed,vortons\n";
            series.precision(9);
        }
        const SoakResult r = RunSoak(name, run, [&](const SoakSample& s) {
            series << s.step << ',' << s.time << ',' << s.energy << ',' << s.enstrophy << ',' << s.maxSpeed
                   << ',' << s.vortons << '\n';
        });
        if (r.status == "Invalid(0)") {
            std::fprintf(stderr, "vorton-bench: %s: %s\n", name.c_str(), r.message.c_str());
            return 2;
        }
        const std::string line = SoakCsvLine(r);
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        if (csv.is_open()) csv << line << "\n" << std::flush;
        const std::vector<std::string> fail = CheckSoak(r);
        std::string s =
            (fail.empty() ? "# PASS " : "# FAIL ") + r.scene + (r.forced ? " (forced)" : " (unforced)");
        for (const std::string& f : fail) s += "; " + f;
        summary.push_back(s);
    }
    for (const std::string& s : summary) std::printf("%s\n", s.c_str());
    return 0;
}

}  // namespace vorton::bench
