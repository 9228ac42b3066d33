// The basis evaluator alone: partition of unity, reproduction of affine maps, the measures and
// normals of known elements, the rule's evaluation against the point evaluation, and the flags.

#include "analysis/basis_values.hpp"
#include "core/error.hpp"

#include <gtest/gtest.h>

namespace mortise {
namespace {

/// A NURBS basis of the given degrees whose extraction is the identity (the Bernstein
/// polynomials), with the given weights (n_local).
LocalBasis bernstein_basis(int dimension, std::array<int, 3> degree, Eigen::VectorXd weights) {
  LocalBasis basis;
  basis.dimension = dimension;
  basis.degree = degree;
  if (dimension == 3)
    for (int d = 0; d < 3; ++d)
      basis.extraction_factors[d] = Eigen::MatrixXd::Identity(degree[d] + 1, degree[d] + 1);
  else
    basis.extraction = Eigen::MatrixXd::Identity(basis.n_local(), basis.n_local());
  basis.weights = std::move(weights);
  return basis;
}

LocalBasis lagrange_basis_of_order(int dimension, int order) {
  LocalBasis basis;
  basis.dimension = dimension;
  basis.degree = {order, order, dimension == 3 ? order : 0};
  for (int i = 0; i <= order; ++i)
    basis.lagrange_nodes.push_back(static_cast<double>(i) / order);
  return basis;
}

/// The image under X = A t + b of the basis's reference nodes (Greville points i / p of the
/// Bernstein polynomials, the Lagrange nodes): nodes that reproduce the affine map.
Eigen::MatrixXd affine_nodes(const LocalBasis& basis, const Eigen::Matrix3d& A,
                             const Eigen::Vector3d& b) {
  Eigen::MatrixXd X(basis.n_local(), 3);
  const int n2 = basis.dimension == 3 ? basis.degree[2] + 1 : 1;
  int a = 0;
  for (int k = 0; k < n2; ++k)
    for (int j = 0; j <= basis.degree[1]; ++j)
      for (int i = 0; i <= basis.degree[0]; ++i, ++a) {
        const std::array<int, 3> index{i, j, k};
        Eigen::Vector3d t = Eigen::Vector3d::Zero();
        for (int d = 0; d < basis.dimension; ++d)
          t[d] = basis.is_nurbs() ? static_cast<double>(index[d]) / basis.degree[d]
                                  : basis.lagrange_nodes[index[d]];
        X.row(a) = (A * t + b).transpose();
      }
  return X;
}

Eigen::Matrix3d shear() {
  Eigen::Matrix3d A;
  A << 2.0, 0.3, 0.1, -0.2, 1.5, 0.4, 0.1, 0.2, 0.7;
  return A;
}

const Eigen::Vector3d offset(0.5, -1.0, 2.0);

TEST(BasisValues, PartitionOfUnityForNurbsAndLagrange) {
  std::vector<LocalBasis> bases;
  Eigen::VectorXd w3 = Eigen::VectorXd::LinSpaced(3 * 4 * 2, 0.5, 2.0);
  bases.push_back(bernstein_basis(3, {2, 3, 1}, w3));
  bases.push_back(bernstein_basis(2, {3, 2, 0}, Eigen::VectorXd::LinSpaced(12, 1.5, 0.7)));
  bases.push_back(lagrange_basis_of_order(3, 2));
  bases.push_back(lagrange_basis_of_order(2, 3));
  for (const LocalBasis& basis : bases) {
    const TensorRule rule = tensor_gauss_rule(basis.dimension, {3, 4, 2});
    const BasisValues v = basis_values(basis, rule, update_values | update_parametric_derivatives);
    ASSERT_EQ(v.values.rows(), rule.n_points());
    for (int q = 0; q < rule.n_points(); ++q) {
      EXPECT_NEAR(v.values.row(q).sum(), 1.0, 1e-14);
      EXPECT_LT(v.parametric[q].colwise().sum().norm(), 1e-13);
    }
  }
}

TEST(BasisValues, AffineVolumeElementsHaveTheMapsVolumeAndGradients) {
  const Eigen::Matrix3d A = shear();
  for (const LocalBasis& basis : {bernstein_basis(3, {2, 1, 3}, Eigen::VectorXd::Ones(3 * 2 * 4)),
                                  lagrange_basis_of_order(3, 2)}) {
    const Eigen::MatrixXd X = affine_nodes(basis, A, offset);
    const TensorRule rule = tensor_gauss_rule(3, {3, 2, 4});
    const BasisValues v = basis_values(
        basis, rule, update_values | update_gradients | update_measure | update_points, X);
    EXPECT_NEAR(v.measure.sum(), A.determinant(), 1e-13);
    for (int q = 0; q < rule.n_points(); ++q) {
      const ParametricPoint t = rule.point(q);
      const Eigen::Vector3d expected = A * Eigen::Vector3d(t[0], t[1], t[2]) + offset;
      EXPECT_LT((v.points.row(q).transpose() - expected).norm(), 1e-13);
      // sum_a X_a (x) dR_a/dX = dX/dX = I
      const Eigen::Matrix3d identity = X.transpose() * v.gradients.middleCols<3>(3 * q);
      EXPECT_LT((identity - Eigen::Matrix3d::Identity()).norm(), 1e-13);
      EXPECT_NEAR(v.measure[q], rule.weight(q) * A.determinant(), 1e-14);
    }
  }
}

TEST(BasisValues, CurvedVolumeGradientsInvertTheJacobian) {
  // Weighted and non-affine: sum_a X_a (x) dR_a/dX = I still holds at every point.
  const LocalBasis basis = bernstein_basis(3, {2, 2, 2}, Eigen::VectorXd::LinSpaced(27, 0.6, 1.4));
  Eigen::MatrixXd X = affine_nodes(basis, shear(), offset);
  for (int a = 0; a < X.rows(); ++a)
    X.row(a) += 0.05 * Eigen::RowVector3d(std::sin(a), std::cos(2.0 * a), std::sin(3.0 * a));
  const TensorRule rule = tensor_gauss_rule(3, {3, 3, 3});
  const BasisValues v = basis_values(basis, rule, update_gradients | update_measure, X);
  for (int q = 0; q < rule.n_points(); ++q) {
    const Eigen::Matrix3d identity = X.transpose() * v.gradients.middleCols<3>(3 * q);
    EXPECT_LT((identity - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_GT(v.measure[q], 0.0);
  }
}

TEST(BasisValues, ThePlanarFacesAreaAndNormal) {
  // A face mapped onto the parallelogram spanned by A's first two columns: area |a_1 x a_2|,
  // normal along a_1 x a_2.
  const Eigen::Matrix3d A = shear();
  const Eigen::Vector3d n = A.col(0).cross(A.col(1));
  for (const LocalBasis& basis :
       {bernstein_basis(2, {2, 3, 0}, Eigen::VectorXd::Ones(12)), lagrange_basis_of_order(2, 2)}) {
    const TensorRule rule = tensor_gauss_rule(2, {3, 4, 1});
    const BasisValues v = basis_values(basis, rule, update_measure | update_normals | update_points,
                                       affine_nodes(basis, A, offset));
    EXPECT_NEAR(v.measure.sum(), n.norm(), 1e-13);
    EXPECT_LT((v.normals.colwise().sum().transpose() - n).norm(), 1e-13);
    for (int q = 0; q < rule.n_points(); ++q) {
      const ParametricPoint t = rule.point(q);
      EXPECT_LT(
          (v.points.row(q).transpose() - (A * Eigen::Vector3d(t[0], t[1], 0.0) + offset)).norm(),
          1e-13);
    }
  }
}

TEST(BasisValues, TheRuleAgreesWithThePointEvaluation) {
  // The volume path's 1D products of extracted Bernstein polynomials against the point kernel,
  // with a non-trivial extraction (a knot inserted in each direction's Bezier element).
  LocalBasis basis = bernstein_basis(3, {2, 3, 1}, Eigen::VectorXd::LinSpaced(24, 0.8, 1.3));
  for (int d = 0; d < 3; ++d) {
    const int n = basis.degree[d] + 1;
    basis.extraction_factors[d] = Eigen::MatrixXd::Identity(n, n);
    basis.extraction_factors[d].topRightCorner(n - 1, n - 1) +=
        0.25 * Eigen::MatrixXd::Identity(n - 1, n - 1);
  }
  const TensorRule rule = tensor_gauss_rule(3, {3, 4, 2});
  const BasisValues v = basis_values(basis, rule, update_values | update_parametric_derivatives);
  Eigen::VectorXd R;
  Eigen::MatrixXd dR;
  for (int q = 0; q < rule.n_points(); ++q) {
    evaluate_local_basis(basis, rule.point(q), R, dR);
    EXPECT_LT((v.values.row(q).transpose() - R).norm(), 1e-14 * R.norm());
    EXPECT_LT((v.parametric[q] - dR).norm(), 1e-13 * dR.norm());
  }
}

TEST(BasisValues, OnlyWhatIsAskedForIsFilled) {
  const LocalBasis basis = lagrange_basis_of_order(3, 1);
  const Eigen::MatrixXd X = affine_nodes(basis, Eigen::Matrix3d::Identity(), offset);
  const BasisValues v = basis_values(basis, tensor_gauss_rule(3, {2, 2, 2}), update_measure, X);
  EXPECT_EQ(v.measure.size(), 8);
  EXPECT_EQ(v.values.size(), 0);
  EXPECT_EQ(v.gradients.size(), 0);
  EXPECT_EQ(v.points.size(), 0);
  EXPECT_TRUE(v.parametric.empty());
  EXPECT_EQ(v.normals.size(), 0);
}

TEST(BasisValues, AnInvertedElementIsRefused) {
  const LocalBasis basis = lagrange_basis_of_order(3, 1);
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(2, 2) = -1.0;
  const Eigen::MatrixXd X = affine_nodes(basis, mirror, offset);
  try {
    basis_values(basis, tensor_gauss_rule(3, {2, 2, 2}), update_measure, X);
    FAIL() << "a left-handed element was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("det(dX/dt) = -1"), std::string::npos) << error.what();
  }
  // Values alone need no geometry and ask nothing of it.
  EXPECT_NO_THROW(basis_values(basis, tensor_gauss_rule(3, {2, 2, 2}), update_values, X));
}

TEST(BasisValues, TheTensorRuleIntegratesItsDegree) {
  // 3 x 2 points: exact for t^5 s^3, with the weights' product summing to 1.
  const TensorRule rule = tensor_gauss_rule(2, {3, 2, 1});
  double sum = 0.0, integral = 0.0;
  for (int q = 0; q < rule.n_points(); ++q) {
    const ParametricPoint t = rule.point(q);
    sum += rule.weight(q);
    integral += rule.weight(q) * std::pow(t[0], 5) * std::pow(t[1], 3);
    EXPECT_EQ(t[2], 0.0);
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(integral, 1.0 / 24.0, 1e-15);
}

} // namespace
} // namespace mortise
