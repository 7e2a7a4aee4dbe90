// SPDX-License-Identifier: MIT
// --compare: run one scene once per velocity setting and write one image of labelled side-by-side
// panels of vorton path lines (the picture of the seed's Figures 4-6: jerky motion shows as wiggly
// path lines, smooth motion as smooth ones). Each panel's label also gives the RMS vorton jerk
// averaged over the drawn history (SPEC §8), the seed's smoothness number.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cli.h"

namespace vorton::demo {

/// One entry of the list: "tree-grid:mollify=2" -> method TreeGrid, overrides {("mollify", "2")}.
struct CompareSetting {
    std::string label;  ///< The entry as written.
    VelocityMethod method = VelocityMethod::TreeGrid;
    std::vector<std::pair<std::string, std::string>> overrides;
};

/// Splits and checks the list (method names, key=value syntax, each value through ApplyOverride on a
/// copy of `scene`). Errors name the offending entry, method or key.
Status ParseCompareList(const std::string& list, const io::Scene& scene, std::vector<CompareSetting>* out);

/// The simulation flags given with --compare are the base of every entry: each must take effect in at
/// least one entry (not overridden there by the same key, and not without effect on its method).
Status CheckBaseFlags(const Options& options, const io::Scene& scene, const std::vector<CompareSetting>& settings);

/// Applies a setting to a scene (method, then overrides in order).
Status ApplySetting(const CompareSetting& setting, io::Scene* scene);

/// Runs the comparison; returns the process exit code (0, 2 invalid input, 3 non-finite).
int RunCompare(const Options& options);

}  // namespace vorton::demo
