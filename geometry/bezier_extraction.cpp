#include "geometry/bezier_extraction.hpp"

#include "geometry/refinement.hpp"

namespace mortise {

BezierExtraction1D bezier_extraction(const KnotVector& kv) {
  const int p = kv.degree();
  std::vector<double> insert;
  const std::vector<double> unique = kv.unique_knots();
  for (size_t k = 1; k + 1 < unique.size(); ++k)
    insert.insert(insert.end(), p - kv.multiplicity(unique[k]), unique[k]);
  KnotVector bezier_knots;
  const Eigen::MatrixXd T = knot_insertion_matrix(kv, insert, &bezier_knots);
  // Old function i = sum_j T(j, i) Bernstein-net function j; the Bernstein net of element e
  // starts at index e p (every interior knot now has multiplicity p).
  BezierExtraction1D result;
  result.degree = p;
  result.breakpoints = unique;
  for (int e = 0; e < kv.n_elements(); ++e) {
    const int first = kv.element_spans()[e] - p;
    result.first_function.push_back(first);
    result.operators.push_back(T.block(e * p, first, p + 1, p + 1).transpose());
  }
  return result;
}

int BezierExtraction::n_elements() const {
  int n = 1;
  for (const BezierExtraction1D& d : directions)
    n *= d.n_elements();
  return n;
}

std::array<int, 3> BezierExtraction::element_index(int element) const {
  std::array<int, 3> index{0, 0, 0};
  for (size_t d = 0; d < directions.size(); ++d) {
    index[d] = element % directions[d].n_elements();
    element /= directions[d].n_elements();
  }
  return index;
}

Eigen::MatrixXd BezierExtraction::element_operator(int element) const {
  const std::array<int, 3> e = element_index(element);
  Eigen::MatrixXd C = Eigen::MatrixXd::Ones(1, 1);
  for (size_t d = 0; d < directions.size(); ++d) {
    const Eigen::MatrixXd& Cd = directions[d].operators[e[d]];
    // Kronecker product with the new direction slower: (Cd (x) C)
    Eigen::MatrixXd K(C.rows() * Cd.rows(), C.cols() * Cd.cols());
    for (int i = 0; i < Cd.rows(); ++i)
      for (int j = 0; j < Cd.cols(); ++j)
        K.block(i * C.rows(), j * C.cols(), C.rows(), C.cols()) = Cd(i, j) * C;
    C = std::move(K);
  }
  return C;
}

std::vector<int> BezierExtraction::element_control_points(const NurbsPatch& patch,
                                                          int element) const {
  const std::array<int, 3> e = element_index(element);
  std::array<int, 3> first{0, 0, 0};
  std::array<int, 3> count{1, 1, 1};
  for (size_t d = 0; d < directions.size(); ++d) {
    first[d] = directions[d].first_function[e[d]];
    count[d] = directions[d].degree + 1;
  }
  std::vector<int> indices;
  indices.reserve(count[0] * count[1] * count[2]);
  for (int k = 0; k < count[2]; ++k)
    for (int j = 0; j < count[1]; ++j)
      for (int i = 0; i < count[0]; ++i)
        indices.push_back(patch.index(first[0] + i, first[1] + j, first[2] + k));
  return indices;
}

BezierExtraction bezier_extraction(const NurbsPatch& patch) {
  BezierExtraction result;
  for (const KnotVector& kv : patch.knot_vectors())
    result.directions.push_back(bezier_extraction(kv));
  return result;
}

HomogeneousNet element_bezier_points(const NurbsPatch& patch, const HomogeneousNet& pw,
                                     const BezierExtraction& extraction, int element) {
  const std::vector<int> indices = extraction.element_control_points(patch, element);
  HomogeneousNet local(indices.size(), 4);
  for (size_t a = 0; a < indices.size(); ++a)
    local.row(a) = pw.row(indices[a]);
  return extraction.element_operator(element).transpose() * local;
}

} // namespace mortise
