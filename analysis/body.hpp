#pragma once
// A deformable body of the analysis: its discretization and its materials.

#include "analysis/discretization.hpp"
#include "analysis/materials.hpp"
#include "core/dof_map.hpp"

#include <map>
#include <string>
#include <vector>

namespace mortise {

struct Body {
  std::string name;
  BodyDiscretization mesh;
  Material material; ///< of every element whose region has no material of its own
  /// Materials of regions (ElementGeometry::region: a NURBS patch, a physical volume of a .msh).
  std::map<int, Material> region_materials;
  const Material& material_of(int region) const {
    const auto found = region_materials.find(region);
    return found == region_materials.end() ? material : found->second;
  }
};

/// The dofs of the bodies' nodes, body after body.
inline DofMap dof_map(const std::vector<Body>& bodies) {
  std::vector<int> nodes;
  for (const Body& body : bodies)
    nodes.push_back(body.mesh.n_nodes());
  return DofMap(nodes);
}

} // namespace mortise
