// SPDX-License-Identifier: MIT
// Internals shared by the C API's translation units (vorton_c.cpp: simulation, particles, scenes;
// vorton_c_bodies.cpp: bodies): the opaque handle, status helpers and C <-> C++ conversions.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "vorton/vorton.h"
#include "vorton/vorton_c.h"

struct vorton_sim {
    std::unique_ptr<vorton::Simulation> sim;
    std::vector<float> scratch;  // Interleaving buffer of vorton_sample_velocity.
};

namespace vorton::capi {

using vorton::Status;
using vorton::StatusCode;

vorton_status Fail(vorton_status code, std::string message);
vorton_status Succeed();
/// Maps a library status to the C status; the message names C fields.
vorton_status FromStatus(const Status& s);
/// Records "function: what" without letting an allocation failure escape (used inside catch handlers).
vorton_status FailNoThrow(vorton_status code, const char* function, const char* what) noexcept;
vorton_status NullArgument(const char* function, const char* argument);
vorton_status StructSizeMismatch(const char* name, std::uint32_t got, std::size_t expected);
/// InvalidArgument naming the function's sim argument when it is NULL, else VORTON_OK.
vorton_status CheckSim(const vorton_sim* sim, const char* function);
vorton::Vec3 V(const float a[3]);
void Put(vorton::Vec3 v, float a[3]);
vorton::Quat Q(const float a[4]);
void Put(vorton::Quat q, float a[4]);

// Runs f() and turns any escaping exception into a status: the C boundary never unwinds.
template <class F>
vorton_status Guard(const char* function, F&& f) noexcept {
    try {
        return f();
    } catch (const std::bad_alloc&) {
        return FailNoThrow(VORTON_ERROR_OUT_OF_MEMORY, function, "out of memory");
    } catch (const std::exception& e) {
        return FailNoThrow(VORTON_ERROR_INTERNAL, function, e.what());
    } catch (...) {
        return FailNoThrow(VORTON_ERROR_INTERNAL, function, "internal error (unknown exception)");
    }
}

// Converts a C enum field, rejecting (never clamping) values out of range.
template <class E>
bool EnumField(const char* field, std::int32_t value, std::int32_t count, E* out, std::string* error) {
    if (value < 0 || value >= count) {
        *error = std::string(field) + " = " + std::to_string(value) + ": expected 0.." + std::to_string(count - 1);
        return false;
    }
    *out = static_cast<E>(value);
    return true;
}

}  // namespace vorton::capi
