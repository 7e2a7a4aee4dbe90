// SPDX-License-Identifier: MIT
// Status values returned across the public API (no exceptions needed by the caller).
#pragma once

#include <string>

namespace vorton {

enum class StatusCode {
    Ok = 0,
    InvalidArgument,  ///< A field or argument has a bad value; the message names it.
    CapacityReached,  ///< A fixed capacity stopped an insertion (emitters, AddVortons).
    NonFinite,        ///< The state became non-finite; the message names the step and stage.
    IoError,          ///< A file could not be read or written.
};

/// Result of an API call. `message` names the field (or JSON path / flag) and the bad value.
struct Status {
    StatusCode code = StatusCode::Ok;
    std::string message;

    bool ok() const { return code == StatusCode::Ok; }
    static Status Ok() { return {}; }
    static Status Invalid(std::string msg) { return {StatusCode::InvalidArgument, std::move(msg)}; }
};

}  // namespace vorton
