// SPDX-License-Identifier: MIT
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sys/wait.h>

namespace vorton::test {

Settings BasicSettings(VelocityMethod method, int threads) {
    Settings s;
    UseClassicDevices(&s);  // the stage under test alone: no remeshing, SFS or relaxation, Euler
    s.velocityMethod = method;
    s.viscosity = 0.0f;
    s.stretching = false;
    s.threads = threads;
    return s;
}

std::vector<VortonDesc> StandardRing(int count, float coreRadius, float circulation) {
    RingDesc d;
    d.count = count;
    d.coreRadius = coreRadius;
    d.circulation = circulation;
    std::vector<VortonDesc> v;
    const Status st = MakeRing(d, 300.0f, &v);
    EXPECT_TRUE(st.ok()) << st.message;
    return v;
}

std::unique_ptr<Simulation> MakeSim(const Settings& s, const std::vector<VortonDesc>& vortons,
                                    const std::vector<Vec3>& tracers) {
    Status st;
    auto sim = Simulation::Create(s, &st);
    EXPECT_TRUE(sim) << st.message;
    if (!sim) return nullptr;
    st = sim->AddVortons(vortons);
    EXPECT_TRUE(st.ok()) << st.message;
    st = sim->AddTracers(tracers);
    EXPECT_TRUE(st.ok()) << st.message;
    return sim;
}

namespace {

bool SameFloats(Span<const float> a, Span<const float> b, const char* name, std::string* where) {
    if (a.size() != b.size()) {
        *where = std::string(name) + ": sizes differ";
        return false;
    }
    if (a.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) != 0) {
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "%s[%zu]: %.9g vs %.9g", name, i, a[i], b[i]);
                *where = buf;
                break;
            }
        return false;
    }
    return true;
}

bool SameVec(const Vec3Span& a, const Vec3Span& b, const char* name, std::string* where) {
    return SameFloats(a.x, b.x, name, where) && SameFloats(a.y, b.y, name, where) && SameFloats(a.z, b.z, name, where);
}

}  // namespace

bool SameState(const Simulation& a, const Simulation& b, std::string* where) {
    return SameVec(a.VortonPositions(), b.VortonPositions(), "position", where) &&
           SameVec(a.VortonVorticity(), b.VortonVorticity(), "vorticity", where) &&
           SameFloats(a.VortonRadii(), b.VortonRadii(), "radius", where) &&
           SameVec(a.TracerPositions(), b.TracerPositions(), "tracer position", where) &&
           SameVec(a.TracerVelocities(), b.TracerVelocities(), "tracer velocity", where) &&
           a.StateHash() == b.StateHash();
}

double RingSpeed(const Simulation& sim) {
    const Vec3Span p = sim.VortonPositions(), w = sim.VortonVorticity(), u = sim.VortonVelocities();
    const Span<const float> r = sim.VortonRadii();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double rho = std::sqrt(double(p.x[i]) * p.x[i] + double(p.y[i]) * p.y[i]);
        if (rho <= 0) continue;
        const double weight = Length(w[i]) * double(r[i]) * r[i] * r[i] / rho;
        num += weight * u.z[i];
        den += weight;
    }
    return den > 0 ? num / den : 0.0;
}

CliResult RunCli(const std::string& args) {
    CliResult r;
    const std::string exe = VORTON_DEMO_EXE;
    if (exe.empty()) return r;
    static int counter = 0;
    const std::string base = "/tmp/vorton_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    const std::string cmd = exe + " " + args + " >" + base + ".out 2>" + base + ".err";
    const int st = std::system(cmd.c_str());
    r.exitCode = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    auto slurp = [](const std::string& p) {
        std::ifstream f(p);
        return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    };
    r.out = slurp(base + ".out");
    r.err = slurp(base + ".err");
    std::remove((base + ".out").c_str());
    std::remove((base + ".err").c_str());
    return r;
}

std::string LastLine(const std::string& s) {
    std::size_t end = s.find_last_not_of('\n');
    if (end == std::string::npos) return "";
    std::size_t start = s.rfind('\n', end);
    return s.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

void ReportValidation(const std::string& name, double expected, double measured, double tolerance) {
    const double err = expected != 0 ? std::fabs(measured - expected) / std::fabs(expected) : std::fabs(measured);
    std::printf("VALIDATION case=%s expected=%.6g measured=%.6g error=%.4g tolerance=%.4g\n", name.c_str(), expected,
                measured, err, tolerance);
}

}  // namespace vorton::test
