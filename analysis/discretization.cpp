#include "analysis/discretization.hpp"

#include "geometry/bezier_extraction.hpp"
#include "geometry/bspline_basis.hpp"
#include "core/error.hpp"
#include "geometry/quadrature.hpp"

#include <algorithm>
#include <array>
#include <unistd.h>

namespace mortise {

int quadrature_points(QuadratureChoice choice, int degree) {
  return choice == QuadratureChoice::p_plus_1 ? degree + 1 : std::max(2 * degree, 2);
}

namespace {

/// estimated_bytes for `elements` elements of degrees `degree` in each direction.
double element_bytes(double elements, std::array<int, 3> degree, QuadratureChoice choice) {
  double local = 1.0, points = 1.0;
  for (const int p : degree) {
    local *= p + 1;
    points *= quadrature_points(choice, p);
  }
  // per point: values, gradients (3 per function), the weight and X; per element: the place of
  // each pair of its nodes in the tangent (SystemAssembler's ranks, 2 bytes)
  return elements * (points * (4.0 * local + 4.0) * 8.0 + 2.0 * local * local);
}

double tangent_bytes(double nodes, std::array<int, 3> degree) {
  double reach = 1.0;
  for (const int p : degree)
    reach *= 2 * p + 1;
  return nodes * 9.0 * reach * 12.0;
}

} // namespace

double estimated_bytes(const MultiPatch& model, QuadratureChoice choice, int lagrange_order) {
  double bytes = 0.0;
  for (const NurbsPatch& patch : model.patches) {
    std::array<int, 3> degree{1, 1, 1};
    double elements = 1.0, nodes = 1.0;
    for (int d = 0; d < patch.parametric_dimension(); ++d) {
      const KnotVector& knots = patch.knot_vector(d);
      degree[d] = lagrange_order > 0 ? lagrange_order : knots.degree();
      elements *= knots.n_elements();
      nodes *= lagrange_order > 0 ? knots.n_elements() * lagrange_order + 1 : knots.n_basis();
    }
    bytes += element_bytes(elements, degree, choice) + tangent_bytes(nodes, degree);
  }
  return bytes;
}

double estimated_bytes(const LagrangeMesh& mesh, QuadratureChoice choice) {
  const std::array<int, 3> degree{mesh.order, mesh.order, mesh.order};
  return element_bytes(mesh.n_elements(), degree, choice) + tangent_bytes(mesh.n_nodes(), degree);
}

double& memory_limit() {
  static double limit = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size)
                                 : 8.0 * (1 << 30);
  }();
  return limit;
}

int LocalBasis::n_local() const {
  int n = 1;
  for (int d = 0; d < dimension; ++d)
    n *= degree[d] + 1;
  return n;
}

namespace {

/// The polynomial tensor-product basis at t (Bernstein for NURBS, before the extraction, or
/// with the extraction's Kronecker factors the extracted B-splines; Lagrange): values into
/// `values` (n_local) and d/dt into `derivatives` (n_local x dim).
template <class Values, class Derivatives>
void polynomial_basis(const LocalBasis& basis, const ParametricPoint& t, Values&& values,
                      Derivatives&& derivatives) {
  const int dim = basis.dimension;
  std::array<Eigen::MatrixXd, 3> univariate;
  for (int d = 0; d < 3; ++d) {
    if (d >= dim) {
      univariate[d] = Eigen::MatrixXd::Ones(2, 1);
      univariate[d](1, 0) = 0.0;
      continue;
    }
    univariate[d].resize(2, basis.degree[d] + 1);
    if (basis.is_nurbs()) {
      bernstein_derivatives(basis.degree[d], t[d], 1, univariate[d]);
      if (basis.extraction_factors[d].size())
        univariate[d] = (univariate[d] * basis.extraction_factors[d].transpose()).eval();
    } else
      lagrange_basis(basis.lagrange_nodes, t[d], 1, univariate[d]);
  }
  int a = 0;
  for (int k = 0; k < univariate[2].cols(); ++k)
    for (int j = 0; j < univariate[1].cols(); ++j)
      for (int i = 0; i < univariate[0].cols(); ++i, ++a) {
        const std::array<int, 3> local{i, j, k};
        values[a] = univariate[0](0, i) * univariate[1](0, j) * univariate[2](0, k);
        for (int d = 0; d < dim; ++d) {
          double product = 1.0;
          for (int e = 0; e < 3; ++e)
            product *= univariate[e](e == d ? 1 : 0, local[e]);
          derivatives(a, d) = product;
        }
      }
}

/// The NURBS functions from the B-splines N and their derivatives dN on the element:
/// R = w N / W, dR = (w dN - R dW) / W with W = w . N (eq. (22)-(23)).
template <class N_type, class dN_type>
void rational_basis(const Eigen::VectorXd& weights, const N_type& N, const dN_type& dN,
                    Eigen::VectorXd& values, Eigen::MatrixXd& derivatives) {
  const double W = weights.dot(N);
  const Eigen::RowVectorXd dW = weights.transpose() * dN;
  values = weights.cwiseProduct(N) / W;
  derivatives = (weights.asDiagonal() * dN - values * dW) / W;
}

} // namespace

void evaluate_local_basis(const LocalBasis& basis, const ParametricPoint& t,
                          Eigen::VectorXd& values, Eigen::MatrixXd& derivatives) {
  const int n = basis.n_local();
  values.resize(n);
  derivatives.resize(n, basis.dimension);
  polynomial_basis(basis, t, values, derivatives);
  if (!basis.is_nurbs())
    return;
  // N = C B (the Bezier extraction of a face; a volume element's factors were applied by
  // polynomial_basis)
  const bool extract = basis.extraction.size() > 0;
  const Eigen::VectorXd N = extract ? Eigen::VectorXd(basis.extraction * values) : values;
  const Eigen::MatrixXd dN =
      extract ? Eigen::MatrixXd(basis.extraction * derivatives) : derivatives;
  rational_basis(basis.weights, N, dN, values, derivatives);
}

namespace {

/// Tensor Gauss rule on [0, 1]^dim with n[d] points in direction d: points and weights.
void tensor_rule(int dim, const std::array<int, 3>& n, std::vector<ParametricPoint>& points,
                 std::vector<double>& weights) {
  std::array<QuadratureRule, 3> rules;
  for (int d = 0; d < 3; ++d)
    rules[d] = d < dim ? gauss_legendre(n[d]) : QuadratureRule{{0.0}, {1.0}};
  points.clear();
  weights.clear();
  for (int k = 0; k < rules[2].size(); ++k)
    for (int j = 0; j < rules[1].size(); ++j)
      for (int i = 0; i < rules[0].size(); ++i) {
        points.push_back({rules[0].points[i], rules[1].points[j], rules[2].points[k]});
        weights.push_back(rules[0].weights[i] * rules[1].weights[j] * rules[2].weights[k]);
      }
}

/// The rows of X of the given nodes: (n_local x 3).
Eigen::MatrixXd node_coordinates(const ControlNet& X, const std::vector<int>& nodes) {
  Eigen::MatrixXd Xe(nodes.size(), 3);
  for (std::size_t a = 0; a < nodes.size(); ++a)
    Xe.row(a) = X.row(nodes[a]);
  return Xe;
}

/// The B-splines (NURBS: before the weights) at the points of a tensor rule of n[d] points per
/// direction, side by side, per point its values and 3 derivatives (n_local x 4 n_q): with the
/// Kronecker factors of C_e, as products of the 1D extracted Bernstein polynomials
/// N_d = C_d B_d (Borden et al. 2011); Lagrange: the polynomials themselves.
Eigen::MatrixXd element_basis_values(const LocalBasis& basis,
                                     const std::vector<ParametricPoint>& points,
                                     const std::array<int, 3>& n) {
  const int n_q = static_cast<int>(points.size());
  Eigen::MatrixXd B(basis.n_local(), 4 * n_q);
  if (!basis.is_nurbs()) {
    for (int q = 0; q < n_q; ++q)
      polynomial_basis(basis, points[q], B.col(4 * q), B.middleCols<3>(4 * q + 1));
  } else {
    MORTISE_ASSERT(basis.extraction_factors[0].size() > 0);
    // Per direction and 1D point (the tensor rule's first direction fastest): (2 x p+1)
    // values and derivatives of the extracted 1D functions.
    std::array<std::vector<Eigen::MatrixXd>, 3> splines;
    for (int d = 0; d < 3; ++d) {
      Eigen::MatrixXd bernstein(2, basis.degree[d] + 1);
      const int stride = d == 0 ? 1 : d == 1 ? n[0] : n[0] * n[1];
      for (int k = 0; k < n[d]; ++k) {
        bernstein_derivatives(basis.degree[d], points[k * stride][d], 1, bernstein);
        splines[d].push_back(bernstein * basis.extraction_factors[d].transpose());
      }
    }
    for (int q = 0; q < n_q; ++q) {
      const std::array<const Eigen::MatrixXd*, 3> spline{
          &splines[0][q % n[0]], &splines[1][(q / n[0]) % n[1]], &splines[2][q / (n[0] * n[1])]};
      int a = 0;
      const Eigen::MatrixXd &s0 = *spline[0], &s1 = *spline[1], &s2 = *spline[2];
      for (int k = 0; k < s2.cols(); ++k)
        for (int j = 0; j < s1.cols(); ++j)
          for (int i = 0; i < s0.cols(); ++i, ++a) {
            const double u = s0(0, i), v = s1(0, j), w = s2(0, k);
            B(a, 4 * q) = u * v * w;
            B(a, 4 * q + 1) = s0(1, i) * v * w;
            B(a, 4 * q + 2) = u * s1(1, j) * w;
            B(a, 4 * q + 3) = u * v * s2(1, k);
          }
    }
  }
  return B;
}

ElementGeometry element_geometry(std::vector<int> nodes, LocalBasis basis, int region,
                                 const ControlNet& X, QuadratureChoice choice) {
  ElementGeometry g;
  g.nodes = std::move(nodes);
  g.basis = std::move(basis);
  g.region = region;
  std::array<int, 3> n;
  for (int d = 0; d < 3; ++d)
    n[d] = quadrature_points(choice, g.basis.degree[d]);
  std::vector<ParametricPoint> points;
  std::vector<double> weights;
  tensor_rule(3, n, points, weights);
  const int n_q = static_cast<int>(points.size());
  const int n_local = g.basis.n_local();
  const Eigen::MatrixXd Xe = node_coordinates(X, g.nodes);
  g.values.resize(n_q, n_local);
  g.gradients.resize(n_local, 3 * n_q);
  g.weights.resize(n_q);
  g.points.resize(n_q, 3);
  const Eigen::MatrixXd B = element_basis_values(g.basis, points, n);
  // Per point, into the element's own storage: R and dR/dt (the quotient rule, as in
  // rational_basis), J = dX/dt, then dR/dX = dR/dt J^-1. Products of this size are coefficient
  // loops (lazyProduct): Eigen's blocked GEMM would pack them first.
  const Eigen::VectorXd& w = g.basis.weights;
  for (int q = 0; q < n_q; ++q) {
    const auto N = B.col(4 * q);
    const auto dN = B.middleCols<3>(4 * q + 1);
    auto dR = g.gradients.middleCols<3>(3 * q);
    if (g.basis.is_nurbs()) {
      const double W = w.dot(N);
      const Eigen::RowVector3d dW = w.transpose().lazyProduct(dN);
      g.values.row(q) = w.cwiseProduct(N).transpose() / W;
      dR = (w.asDiagonal() * dN - g.values.row(q).transpose().lazyProduct(dW)) / W;
    } else {
      g.values.row(q) = N.transpose();
      dR = dN;
    }
    const Eigen::Matrix3d J = Xe.transpose().lazyProduct(dR); // dX/dt
    const double det = J.determinant();
    MORTISE_CHECK(det > 0.0, "element with det(dX/dt) = "
                                 << det
                                 << " <= 0 at a quadrature point: the geometry is inverted "
                                    "or its patch is left-handed");
    const Eigen::Matrix3d J_inverse = J.inverse();
    for (int a = 0; a < n_local; ++a)
      dR.row(a) = (dR.row(a) * J_inverse).eval();
    g.weights[q] = weights[q] * det;
    g.points.row(q) = g.values.row(q).lazyProduct(Xe);
  }
  return g;
}

FaceGeometry face_geometry(std::vector<int> nodes, LocalBasis basis, int element,
                           const ControlNet& X, QuadratureChoice choice) {
  FaceGeometry g;
  g.nodes = std::move(nodes);
  g.basis = std::move(basis);
  g.element = element;
  std::array<int, 3> n{quadrature_points(choice, g.basis.degree[0]),
                       quadrature_points(choice, g.basis.degree[1]), 1};
  std::vector<ParametricPoint> points;
  std::vector<double> weights;
  tensor_rule(2, n, points, weights);
  const int n_q = static_cast<int>(points.size());
  const int n_local = g.basis.n_local();
  const Eigen::MatrixXd Xe = node_coordinates(X, g.nodes);
  g.values.resize(n_q, n_local);
  g.normals.resize(n_q, 3);
  g.points.resize(n_q, 3);
  g.derivatives.resize(n_q);
  g.gauss_weights.resize(n_q);
  Eigen::VectorXd R;
  Eigen::MatrixXd dR;
  for (int q = 0; q < n_q; ++q) {
    evaluate_local_basis(g.basis, points[q], R, dR);
    const Eigen::Matrix<double, 3, 2> T = Xe.transpose() * dR;
    g.values.row(q) = R.transpose();
    g.normals.row(q) = weights[q] * T.col(0).cross(T.col(1)).transpose();
    g.points.row(q) = (Xe.transpose() * R).transpose();
    g.derivatives[q] = dR;
    g.gauss_weights[q] = weights[q];
  }
  return g;
}

LocalBasis nurbs_local_basis(const BezierExtraction& extraction, const NurbsPatch& patch,
                             int element, const std::vector<int>& local_indices) {
  LocalBasis basis;
  basis.dimension = patch.parametric_dimension();
  for (int d = 0; d < basis.dimension; ++d)
    basis.degree[d] = patch.degree(d);
  // A volume element keeps C_e as its Kronecker factors only (C_e itself: 32 KB at p = 3).
  if (basis.dimension == 3) {
    const std::array<int, 3> e = extraction.element_index(element);
    for (int d = 0; d < 3; ++d)
      basis.extraction_factors[d] = extraction.directions[d].operators[e[d]];
  } else {
    basis.extraction = extraction.element_operator(element);
  }
  basis.weights.resize(static_cast<int>(local_indices.size()));
  for (std::size_t a = 0; a < local_indices.size(); ++a)
    basis.weights[a] = patch.weights()[local_indices[a]];
  return basis;
}

} // namespace

std::vector<int> BodyDiscretization::boundary_nodes(const std::string& name) const {
  const auto found = faces.find(name);
  if (found == faces.end()) {
    std::string known;
    for (const auto& [n, f] : faces)
      known += (known.empty() ? "" : ", ") + n;
    throw Error("no boundary named \"" + name + "\"; the body has " +
                (known.empty() ? std::string("none") : known));
  }
  std::vector<int> nodes;
  for (const FaceGeometry& f : found->second)
    nodes.insert(nodes.end(), f.nodes.begin(), f.nodes.end());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

namespace {

/// Faces of named boundaries: the elements of boundary(patch, side), whose control points are
/// boundary_indices(patch, side) of the volume.
void add_boundary_faces(const MultiPatch& multipatch, const std::vector<std::vector<int>>& global,
                        const std::vector<int>& first_element, QuadratureChoice choice,
                        BodyDiscretization& body) {
  for (const auto& [name, sides] : multipatch.boundaries) {
    std::vector<FaceGeometry>& faces = body.faces[name];
    for (const PatchSide& s : sides) {
      const NurbsPatch& patch = multipatch.patches[s.patch];
      const NurbsPatch face = boundary(patch, s.side);
      const std::vector<int> on_volume = boundary_indices(patch, s.side);
      const BezierExtraction extraction = bezier_extraction(face);
      const int d = side_direction(s.side);
      const bool is_max = side_is_max(s.side);
      const int f0 = is_max ? (d + 1) % 3 : (d + 2) % 3;
      const int f1 = is_max ? (d + 2) % 3 : (d + 1) % 3;
      for (int e = 0; e < extraction.n_elements(); ++e) {
        const std::vector<int> local = extraction.element_control_points(face, e);
        std::vector<int> nodes;
        for (const int a : local)
          nodes.push_back(global[s.patch][on_volume[a]]);
        // the volume element behind the face element
        const std::array<int, 3> fe = extraction.element_index(e);
        std::array<int, 3> ve{0, 0, 0};
        ve[d] = is_max ? patch.n_elements(d) - 1 : 0;
        ve[f0] = fe[0];
        ve[f1] = fe[1];
        const int element = first_element[s.patch] + ve[0] +
                            patch.n_elements(0) * (ve[1] + patch.n_elements(1) * ve[2]);
        faces.push_back(face_geometry(nodes, nurbs_local_basis(extraction, face, e, local), element,
                                      body.reference_nodes, choice));
      }
    }
  }
}

} // namespace

BodyDiscretization discretize(const MultiPatch& multipatch, QuadratureChoice choice) {
  MORTISE_CHECK(multipatch.parametric_dimension() == 3,
                "the analysis needs volume patches; the model has "
                    << multipatch.parametric_dimension() << " parametric directions");
  BodyDiscretization body;
  body.nurbs = true;
  int n_nodes = 0;
  const std::vector<std::vector<int>> global = global_control_points(multipatch, n_nodes);
  body.reference_nodes.resize(n_nodes, 3);
  std::vector<int> first_element(multipatch.patches.size());
  std::vector<BezierExtraction> extractions;
  for (std::size_t p = 0; p < multipatch.patches.size(); ++p) {
    const NurbsPatch& patch = multipatch.patches[p];
    for (int a = 0; a < patch.n_control_points(); ++a)
      body.reference_nodes.row(global[p][a]) = patch.control_points().row(a);
    extractions.push_back(bezier_extraction(patch));
  }
  for (std::size_t p = 0; p < multipatch.patches.size(); ++p) {
    const NurbsPatch& patch = multipatch.patches[p];
    const BezierExtraction& extraction = extractions[p];
    const int first = static_cast<int>(body.elements.size());
    const int n_elements = extraction.n_elements();
    first_element[p] = first;
    body.elements.resize(first + n_elements);
    // The elements in parallel, each on its own; the first failing one (by index) is reported.
    int failed = n_elements;
    std::string failure;
#pragma omp parallel for schedule(dynamic, 16)
    for (int e = 0; e < n_elements; ++e) {
      const std::vector<int> local = extraction.element_control_points(patch, e);
      std::vector<int> nodes;
      for (const int a : local)
        nodes.push_back(global[p][a]);
      try {
        body.elements[first + e] =
            element_geometry(nodes, nurbs_local_basis(extraction, patch, e, local),
                             static_cast<int>(p), body.reference_nodes, choice);
      } catch (const Error& error) {
#pragma omp critical(mortise_discretize_failure)
        if (e < failed) {
          failed = e;
          failure = error.what();
        }
      }
    }
    if (failed < n_elements)
      throw Error("patch " + std::to_string(p) + ", element " + std::to_string(failed) + ": " +
                  failure);
  }
  add_boundary_faces(multipatch, global, first_element, choice, body);
  return body;
}

BodyDiscretization discretize(const LagrangeMesh& mesh, QuadratureChoice choice) {
  BodyDiscretization body;
  body.nurbs = false;
  body.reference_nodes = mesh.nodes;
  LocalBasis volume;
  volume.dimension = 3;
  volume.degree = {mesh.order, mesh.order, mesh.order};
  volume.lagrange_nodes = lagrange_nodes(mesh.order, mesh.placement);
  LocalBasis face = volume;
  face.dimension = 2;
  face.degree = {mesh.order, mesh.order, 0};
  // The elements in parallel, each on its own; the first failing one (by index) is reported.
  const int n_elements = mesh.n_elements();
  body.elements.resize(n_elements);
  int failed = n_elements;
  std::string failure;
#pragma omp parallel for schedule(dynamic, 16)
  for (int e = 0; e < n_elements; ++e) {
    const std::vector<int> nodes(mesh.element_nodes(e),
                                 mesh.element_nodes(e) + mesh.nodes_per_element());
    try {
      body.elements[e] =
          element_geometry(nodes, volume, mesh.element_patch[e], body.reference_nodes, choice);
    } catch (const Error& error) {
#pragma omp critical(mortise_discretize_failure)
      if (e < failed) {
        failed = e;
        failure = error.what();
      }
    }
  }
  if (failed < n_elements)
    throw Error("element " + std::to_string(failed) + ": " + failure);
  for (const auto& [name, quads] : mesh.boundaries) {
    std::vector<FaceGeometry>& faces = body.faces[name];
    for (int q = 0; q < quads.size(); ++q) {
      const int* first = quads.connectivity.data() + q * mesh.nodes_per_face();
      faces.push_back(face_geometry(std::vector<int>(first, first + mesh.nodes_per_face()), face,
                                    quads.element[q], body.reference_nodes, choice));
    }
  }
  return body;
}

} // namespace mortise
