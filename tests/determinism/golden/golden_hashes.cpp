// SPDX-License-Identifier: MIT
// vorton-golden: the cross-platform determinism check. Runs every case of the golden table
// (tests/determinism/golden/golden_hashes.txt: scene x method x steps, with bodies, emitters, heat,
// combustion, sub-stepping and snapshot-restore cases) and compares each final state hash with the table.
// Every build — any thread count, Debug or Release, gcc or clang, x86-64 at any ISA level or ARM64 — must
// print the same hashes (docs/determinism.md). A change that alters bits updates the table on purpose with
// tools/update-golden-hashes.sh (this program's --write mode) and says why in its commit.
//
//   vorton-golden [--table FILE] [--threads N] [--only CASE] [--write] [--list]
//
// Exit codes: 0 all hashes match, 1 a hash differs (or a restored run diverged), 2 bad input.
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene.h"
#include "vorton/vorton.h"

#ifndef VORTON_GOLDEN_TABLE
#define VORTON_GOLDEN_TABLE "golden_hashes.txt"
#endif

namespace {

using namespace vorton;

const char* const kUpdateCommand = "tools/update-golden-hashes.sh";

// One row of the table: name scene method steps vortons tracers options hash.
struct Case {
    std::string name, scene, method, options, hash;
    int steps = 0;
    long vortons = 0, tracers = 0;
    int line = 0;
};

// Options: "-" or a comma list of integrator=NAME, substeps (adaptive sub-stepping on), restore=K (save a
// snapshot after step K, restore it into a new simulation, run the rest there; the uninterrupted run must
// give the same hash), classic (the seed's pipeline without the long-run devices, vorton::UseClassicDevices:
// Euler, no remeshing, SFS or relaxation). Without them a case runs the library defaults.
struct Options {
    bool hasIntegrator = false;
    Integrator integrator = Integrator::Euler;
    bool classic = false;
    bool substeps = false;
    int restoreAt = -1;
};

bool Fail(const std::string& msg) {
    std::fprintf(stderr, "vorton-golden: %s\n", msg.c_str());
    return false;
}

// Reports an error of a case run; RunCase returns its value, the empty hash.
std::string Error(const std::string& msg) {
    Fail(msg);
    return "";
}

bool ParseOptions(const Case& c, const std::string& where, Options* o) {
    if (c.options == "-") return true;
    std::stringstream ss(c.options);
    for (std::string item; std::getline(ss, item, ',');) {
        if (item == "substeps") {
            o->substeps = true;
        } else if (item == "classic") {
            o->classic = true;
        } else if (item.rfind("integrator=", 0) == 0) {
            o->hasIntegrator = true;
            if (!Parse(item.substr(11), &o->integrator))
                return Fail(where + ": options: unknown integrator '" + item.substr(11) + "'");
        } else if (item.rfind("restore=", 0) == 0) {
            o->restoreAt = std::atoi(item.c_str() + 8);
            if (o->restoreAt < 1 || o->restoreAt >= c.steps)
                return Fail(where + ": options: restore=" + item.substr(8) + " must be in [1, steps)");
        } else {
            return Fail(where + ": options: unknown option '" + item +
                        "' (integrator=NAME, substeps, restore=K, classic)");
        }
    }
    return true;
}

bool ReadTable(const std::string& path, std::vector<std::string>* lines, std::vector<Case>* cases) {
    std::ifstream f(path);
    if (!f) return Fail(path + ": cannot open the golden table");
    int n = 0;
    for (std::string line; std::getline(f, line);) {
        lines->push_back(line);
        ++n;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        Case c;
        c.line = n;
        if (!(ls >> c.name >> c.scene >> c.method >> c.steps >> c.vortons >> c.tracers >> c.options >>
              c.hash))
            return Fail(path + ":" + std::to_string(n) +
                        ": expected 8 columns: name scene method steps vortons tracers options hash");
        if (c.steps < 1)
            return Fail(path + ":" + std::to_string(n) + ": steps " + std::to_string(c.steps) + " < 1");
        cases->push_back(c);
    }
    return true;
}

// Runs one case and returns its final state hash as 16 hex digits ("" after an error, reported).
std::string RunCase(const Case& c, int threads, const std::string& where) {
    Options o;
    if (!ParseOptions(c, where, &o)) return "";
    io::Scene scene;
    Status st = io::LoadScene(c.scene, &scene);
    if (!st.ok()) return Error(where + ": scene: " + st.message);
    if (!Parse(c.method, &scene.settings.velocityMethod))
        return Error(where + ": unknown method '" + c.method + "'");
    if (o.classic) UseClassicDevices(&scene.settings);
    if (o.hasIntegrator) scene.settings.integrator = o.integrator;
    scene.settings.adaptiveSubsteps = scene.settings.adaptiveSubsteps || o.substeps;
    scene.settings.threads = threads;
    auto make = [&]() {
        std::unique_ptr<Simulation> sim = io::CreateSimulation(scene, c.vortons, c.tracers, &st);
        if (!sim) Fail(where + ": " + st.message);
        return sim;
    };
    auto steps = [&](Simulation* sim, int from, int to) {
        for (int k = from; k < to; ++k) {
            const StepStatus ss = sim->Step(scene.dt);
            if (!ss.ok()) return Fail(where + ": step " + std::to_string(k + 1) + ": " + ss.status.message);
        }
        return true;
    };
    std::unique_ptr<Simulation> sim = make();
    if (!sim) return "";
    const int first = o.restoreAt > 0 ? o.restoreAt : c.steps;
    if (!steps(sim.get(), 0, first)) return "";
    if (o.restoreAt > 0) {
        std::vector<std::uint8_t> blob;
        st = sim->SaveSnapshot(&blob);
        if (!st.ok()) return Error(where + ": SaveSnapshot: " + st.message);
        std::unique_ptr<Simulation> restored = make();
        if (!restored) return "";
        st = restored->RestoreSnapshot(blob.data(), blob.size());
        if (!st.ok()) return Error(where + ": RestoreSnapshot: " + st.message);
        if (!steps(sim.get(), first, c.steps) || !steps(restored.get(), first, c.steps)) return "";
        if (restored->StateHash() != sim->StateHash()) {
            char msg[160];
            std::snprintf(msg, sizeof msg, "restored run %016" PRIx64 " != uninterrupted run %016" PRIx64,
                          restored->StateHash(), sim->StateHash());
            return Error(where + ": " + msg);
        }
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016" PRIx64, sim->StateHash());
    return hex;
}

// Rewrites the hash column (the last one) of each case line, keeping comments and layout.
bool WriteTable(const std::string& path, std::vector<std::string> lines, const std::vector<Case>& cases,
                const std::vector<std::string>& hashes) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
        std::string& line = lines[std::size_t(cases[i].line - 1)];
        const std::size_t at = line.rfind(cases[i].hash);
        line.replace(at, cases[i].hash.size(), hashes[i]);
    }
    std::ofstream f(path);
    for (const std::string& l : lines) f << l << "\n";
    if (!f) return Fail(path + ": cannot write");
    return true;
}

int Usage(const char* why) {
    std::fprintf(stderr,
                 "vorton-golden: %s\nusage: vorton-golden [--table FILE] [--threads N] [--only CASE] "
                 "[--write] [--list]\n",
                 why);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string table = VORTON_GOLDEN_TABLE, only;
    int threads = 1;
    bool write = false, list = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (a == "--table" && hasValue) {
            table = argv[++i];
        } else if (a == "--threads" && hasValue) {
            threads = std::atoi(argv[++i]);
            if (threads < 1 || threads > 256)
                return Usage(("--threads: " + std::string(argv[i]) + " not in [1, 256]").c_str());
        } else if (a == "--only" && hasValue) {
            only = argv[++i];
        } else if (a == "--write") {
            write = true;
        } else if (a == "--list") {
            list = true;
        } else {
            return Usage(("unknown argument '" + a + "'").c_str());
        }
    }
    std::vector<std::string> lines;
    std::vector<Case> cases;
    if (!ReadTable(table, &lines, &cases)) return 2;
    std::vector<std::string> hashes;
    int mismatches = 0, errors = 0, run = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Case& c : cases) {
        if (list) {
            std::printf("%s\n", c.name.c_str());
            continue;
        }
        if (!only.empty() && c.name != only) {
            hashes.push_back(c.hash);
            continue;
        }
        ++run;
        const auto c0 = std::chrono::steady_clock::now();
        const std::string where = table + ":" + std::to_string(c.line) + " (" + c.name + ")";
        const std::string h = RunCase(c, threads, where);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        if (h.empty()) {
            ++errors;
            hashes.push_back(c.hash);
            continue;
        }
        hashes.push_back(h);
        if (h == c.hash) {
            std::printf("ok        %-28s %s  %6.2f s\n", c.name.c_str(), h.c_str(), s);
        } else {
            ++mismatches;
            std::printf("%s %-28s expected %s, actual %s  %6.2f s\n", write ? "updated  " : "MISMATCH ",
                        c.name.c_str(), c.hash.c_str(), h.c_str(), s);
        }
        std::fflush(stdout);
    }
    if (list) return 0;
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("vorton-golden: %d case%s, %d thread%s, %d mismatch%s, %d error%s, %.1f s\n", run,
                run == 1 ? "" : "s", threads, threads == 1 ? "" : "s", mismatches,
                mismatches == 1 ? "" : "es", errors, errors == 1 ? "" : "s", total);
    if (run == 0) return Usage(("--only: no case named '" + only + "'").c_str());
    if (errors > 0) return 2;
    if (write) {
        if (mismatches > 0 && !WriteTable(table, lines, cases, hashes)) return 2;
        std::printf("vorton-golden: %s %s\n", mismatches > 0 ? "rewrote" : "unchanged:", table.c_str());
        return 0;
    }
    if (mismatches > 0) {
        std::printf(
            "vorton-golden: the state hashes above differ from the golden table %s.\n"
            "  A bug if this build (compiler, architecture, thread count) should match the table.\n"
            "  A change that alters bits on purpose regenerates the table with\n"
            "      %s\n"
            "  and says why in its commit (docs/determinism.md).\n",
            table.c_str(), kUpdateCommand);
        return 1;
    }
    return 0;
}
