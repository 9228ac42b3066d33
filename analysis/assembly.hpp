#pragma once
// The global system of several bodies: a DofMap of 3 displacement components per node, the sparse
// pattern built once, and parallel assembly (OpenMP) whose result does not depend on the thread
// count: element kernels run in parallel in blocks, their results are scattered in element order.

#include "analysis/discretization.hpp"
#include "analysis/materials.hpp"

#include <Eigen/SparseCore>

#include <map>
#include <string>
#include <vector>

namespace mortise {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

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

/// Global dof of (body, node, component): offset[body] + 3 node + component.
struct DofMap {
  std::vector<int> offset;
  int n_dofs = 0;
  explicit DofMap(const std::vector<Body>& bodies);
  int dof(int body, int node, int component) const { return offset[body] + 3 * node + component; }
};

class SystemAssembler {
public:
  explicit SystemAssembler(const std::vector<Body>& bodies);

  const DofMap& dofs() const { return dofs_; }
  /// The tangent with the pattern of all element couplings (values from the last assembly).
  SparseMatrix& tangent() { return tangent_; }
  const SparseMatrix& tangent() const { return tangent_; }

  struct Result {
    bool valid = true;           ///< false if a material point was inverted
    int body = -1, element = -1; ///< where, if not valid
  };
  /// Internal forces R (n_dofs) at the displacement u and, if with_tangent, the tangent.
  Result assemble(const Eigen::VectorXd& u, Eigen::VectorXd& R, bool with_tangent);

  /// Adds a local matrix (rows and columns: the global dofs `dofs`) to the tangent; the dofs must
  /// be coupled in the pattern (all of one element, or of a face of one element).
  void add_to_tangent(const std::vector<int>& dofs, const Eigen::MatrixXd& local);

private:
  const std::vector<Body>& bodies_;
  DofMap dofs_;
  SparseMatrix tangent_;
};

/// Sets the rows and columns of the given dofs to those of the identity (the symmetric
/// elimination of Dirichlet conditions for an increment that is zero there); keeps the pattern.
void eliminate_dofs(SparseMatrix& K, const std::vector<char>& is_constrained);

} // namespace mortise
