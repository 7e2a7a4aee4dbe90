// SPDX-License-Identifier: MIT
// TEMPORARY placeholder until the treecode lands (issue 3): evaluates exactly by direct summation.
#include "velocity/treecode.h"

#include "velocity/direct.h"

namespace vorton::detail {

class TreeCode {};
void TreeCodeDeleter::operator()(TreeCode* t) const { delete t; }
TreeCodePtr CreateTreeCode() { return TreeCodePtr(new TreeCode); }
void BuildTree(TreeCode&, const SourceSet&, const UniformGrid&, LeafMode) {}
void TreeVelocity(const TreeCode&, const SourceSet& src, float, const Vec3Array& targets, Vec3Array* u) {
    DirectVelocity(src, targets, u);
}

}  // namespace vorton::detail
