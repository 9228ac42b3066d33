#pragma once
// The numbering of the displacement unknowns of several bodies, shared by the analysis (which
// builds it from its bodies, analysis/body.hpp) and the contact (which reads it).

#include <span>
#include <vector>

namespace mortise {

/// Global dof of (body, node, component): offset[body] + 3 node + component.
struct DofMap {
  std::vector<int> offset;
  int n_dofs = 0;
  /// Bodies of the given numbers of nodes, numbered one after the other.
  explicit DofMap(std::span<const int> nodes_per_body) {
    for (const int n : nodes_per_body) {
      offset.push_back(n_dofs);
      n_dofs += 3 * n;
    }
  }
  int dof(int body, int node, int component) const { return offset[body] + 3 * node + component; }
};

} // namespace mortise
