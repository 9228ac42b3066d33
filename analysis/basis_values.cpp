#include "analysis/basis_values.hpp"

#include "core/error.hpp"
#include "geometry/bspline_basis.hpp"
#include "geometry/lagrange_mesh.hpp"

namespace mortise {

int LocalBasis::n_local() const {
  int n = 1;
  for (int d = 0; d < dimension; ++d)
    n *= degree[d] + 1;
  return n;
}

int TensorRule::n_points() const {
  return directions[0].size() * directions[1].size() * directions[2].size();
}

ParametricPoint TensorRule::point(int q) const {
  const int n0 = directions[0].size(), n1 = directions[1].size();
  return {directions[0].points[q % n0], directions[1].points[(q / n0) % n1],
          directions[2].points[q / (n0 * n1)]};
}

double TensorRule::weight(int q) const {
  const int n0 = directions[0].size(), n1 = directions[1].size();
  return directions[0].weights[q % n0] * directions[1].weights[(q / n0) % n1] *
         directions[2].weights[q / (n0 * n1)];
}

TensorRule tensor_gauss_rule(int dimension, const std::array<int, 3>& n) {
  TensorRule rule;
  rule.dimension = dimension;
  for (int d = 0; d < 3; ++d)
    rule.directions[d] = d < dimension ? gauss_legendre(n[d]) : QuadratureRule{{0.0}, {1.0}};
  return rule;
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

/// The B-splines (NURBS: before the weights) of a volume element at the points of a tensor rule,
/// side by side, per point its values and 3 derivatives (n_local x 4 n_q): with the Kronecker
/// factors of C_e, as products of the 1D extracted Bernstein polynomials N_d = C_d B_d, each
/// evaluated once per 1D point (Borden et al. 2011); Lagrange: the polynomials themselves.
Eigen::MatrixXd volume_splines(const LocalBasis& basis, const TensorRule& rule) {
  const int n_q = rule.n_points();
  Eigen::MatrixXd B(basis.n_local(), 4 * n_q);
  if (!basis.is_nurbs()) {
    for (int q = 0; q < n_q; ++q)
      polynomial_basis(basis, rule.point(q), B.col(4 * q), B.middleCols<3>(4 * q + 1));
    return B;
  }
  MORTISE_ASSERT(basis.extraction_factors[0].size() > 0);
  // Per direction and 1D point: (2 x p+1) values and derivatives of the extracted 1D functions.
  std::array<std::vector<Eigen::MatrixXd>, 3> splines;
  for (int d = 0; d < 3; ++d) {
    Eigen::MatrixXd bernstein(2, basis.degree[d] + 1);
    for (const double t : rule.directions[d].points) {
      bernstein_derivatives(basis.degree[d], t, 1, bernstein);
      splines[d].push_back(bernstein * basis.extraction_factors[d].transpose());
    }
  }
  const int n0 = rule.directions[0].size(), n1 = rule.directions[1].size();
  for (int q = 0; q < n_q; ++q) {
    const Eigen::MatrixXd &s0 = splines[0][q % n0], &s1 = splines[1][(q / n0) % n1],
                          &s2 = splines[2][q / (n0 * n1)];
    int a = 0;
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
  return B;
}

/// Volume elements, point by point into the result's own storage: R and dR/dt (the quotient
/// rule, as in evaluate_local_basis), J = dX/dt, then dR/dX = dR/dt J^-1. Products of this size
/// are coefficient loops (lazyProduct): Eigen's blocked GEMM would pack them first.
void volume_values(const LocalBasis& basis, const TensorRule& rule, unsigned update,
                   const Eigen::MatrixXd& X, BasisValues& v) {
  const int n_q = rule.n_points(), n_local = basis.n_local();
  const bool geometry = update & (update_gradients | update_measure | update_points);
  v.values.resize(n_q, n_local);
  v.gradients.resize(n_local, 3 * n_q);
  const Eigen::MatrixXd B = volume_splines(basis, rule);
  const Eigen::VectorXd& w = basis.weights;
  for (int q = 0; q < n_q; ++q) {
    const auto N = B.col(4 * q);
    const auto dN = B.middleCols<3>(4 * q + 1);
    auto dR = v.gradients.middleCols<3>(3 * q);
    if (basis.is_nurbs()) {
      const double W = w.dot(N);
      const Eigen::RowVector3d dW = w.transpose().lazyProduct(dN);
      v.values.row(q) = w.cwiseProduct(N).transpose() / W;
      dR = (w.asDiagonal() * dN - v.values.row(q).transpose().lazyProduct(dW)) / W;
    } else {
      v.values.row(q) = N.transpose();
      dR = dN;
    }
    if (update & update_parametric_derivatives)
      v.parametric[q] = dR;
    if (!geometry)
      continue;
    const Eigen::Matrix3d J = X.transpose().lazyProduct(dR); // dX/dt
    const double det = J.determinant();
    if (update & (update_gradients | update_measure))
      MORTISE_CHECK(det > 0.0, "element with det(dX/dt) = "
                                   << det
                                   << " <= 0 at a quadrature point: the geometry is inverted "
                                      "or its patch is left-handed");
    if (update & update_gradients) {
      const Eigen::Matrix3d J_inverse = J.inverse();
      for (int a = 0; a < n_local; ++a)
        dR.row(a) = (dR.row(a) * J_inverse).eval();
    }
    if (update & update_measure)
      v.measure[q] = rule.weight(q) * det;
    if (update & update_points)
      v.points.row(q) = v.values.row(q).lazyProduct(X);
  }
  if (!(update & update_values))
    v.values.resize(0, 0);
  if (!(update & update_gradients))
    v.gradients.resize(0, 0);
}

/// Faces (and any basis of dimension 2), point by point with evaluate_local_basis: the tangents
/// T = dX/dt give the normal T_1 x T_2 and the area Jacobian |T_1 x T_2|.
void face_values(const LocalBasis& basis, const TensorRule& rule, unsigned update,
                 const Eigen::MatrixXd& X, BasisValues& v) {
  MORTISE_ASSERT(basis.dimension == 2 || !(update & (update_measure | update_normals)));
  Eigen::VectorXd R;
  Eigen::MatrixXd dR;
  for (int q = 0; q < rule.n_points(); ++q) {
    evaluate_local_basis(basis, rule.point(q), R, dR);
    if (update & update_values)
      v.values.row(q) = R.transpose();
    if (update & update_parametric_derivatives)
      v.parametric[q] = dR;
    if (update & (update_measure | update_normals)) {
      const Eigen::Matrix<double, 3, 2> T = X.transpose() * dR;
      const Eigen::Vector3d normal = T.col(0).cross(T.col(1));
      if (update & update_normals)
        v.normals.row(q) = rule.weight(q) * normal.transpose();
      if (update & update_measure)
        v.measure[q] = rule.weight(q) * normal.norm();
    }
    if (update & update_points)
      v.points.row(q) = (X.transpose() * R).transpose();
  }
}

} // namespace

BasisValues basis_values(const LocalBasis& basis, const TensorRule& rule, unsigned update,
                         const Eigen::MatrixXd& X) {
  MORTISE_ASSERT(rule.dimension == basis.dimension);
  MORTISE_ASSERT(!(update & update_gradients) || basis.dimension == 3);
  MORTISE_ASSERT(!(update & (update_gradients | update_points | update_measure | update_normals)) ||
                 (X.rows() == basis.n_local() && X.cols() == 3));
  const int n_q = rule.n_points();
  BasisValues v;
  if (update & update_values)
    v.values.resize(n_q, basis.n_local());
  if (update & update_parametric_derivatives)
    v.parametric.resize(n_q);
  if (update & update_points)
    v.points.resize(n_q, 3);
  if (update & update_measure)
    v.measure.resize(n_q);
  if (update & update_normals)
    v.normals.resize(n_q, 3);
  if (basis.dimension == 3)
    volume_values(basis, rule, update, X, v);
  else
    face_values(basis, rule, update, X, v);
  return v;
}

void evaluate_local_basis(const LocalBasis& basis, const ParametricPoint& t,
                          Eigen::VectorXd& values, Eigen::MatrixXd& derivatives) {
  const int n = basis.n_local();
  values.resize(n);
  derivatives.resize(n, basis.dimension);
  polynomial_basis(basis, t, values, derivatives);
  if (!basis.is_nurbs())
    return;
  // N = C B (the Bezier extraction of a face; a volume element's factors were applied by
  // polynomial_basis), then R = w N / W, dR = (w dN - R dW) / W with W = w . N (eq. (22)-(23))
  const bool extract = basis.extraction.size() > 0;
  const Eigen::VectorXd N = extract ? Eigen::VectorXd(basis.extraction * values) : values;
  const Eigen::MatrixXd dN =
      extract ? Eigen::MatrixXd(basis.extraction * derivatives) : derivatives;
  const double W = basis.weights.dot(N);
  const Eigen::RowVectorXd dW = basis.weights.transpose() * dN;
  values = basis.weights.cwiseProduct(N) / W;
  derivatives = (basis.weights.asDiagonal() * dN - values * dW) / W;
}

} // namespace mortise
