#include "geometry/nurbs_patch.hpp"

#include "core/error.hpp"
#include "geometry/bspline_basis.hpp"

#include <cmath>

namespace mortise {

std::string side_name(Side side) {
  static const char* names[] = {"u_min", "u_max", "v_min", "v_max", "w_min", "w_max"};
  return names[static_cast<int>(side) - 1];
}

Side side_from_name(const std::string& name) {
  for (int s = 1; s <= 6; ++s)
    if (side_name(static_cast<Side>(s)) == name)
      return static_cast<Side>(s);
  throw Error("unknown side \"" + name +
              "\"; expected one of u_min, u_max, v_min, v_max, w_min, "
              "w_max");
}

NurbsPatch::NurbsPatch(std::vector<KnotVector> knot_vectors, ControlNet control_points,
                       Eigen::VectorXd weights)
    : knot_vectors_(std::move(knot_vectors)), control_points_(std::move(control_points)),
      weights_(std::move(weights)) {
  const int dim = parametric_dimension();
  MORTISE_CHECK(dim >= 1 && dim <= 3,
                "a patch has 1, 2 or 3 parametric directions, got " << dim << " knot vectors");
  long expected = 1;
  for (int d = 0; d < dim; ++d)
    expected *= knot_vectors_[d].n_basis();
  MORTISE_CHECK(control_points_.rows() == expected, "the knot vectors and degrees call for "
                                                        << expected << " control points, got "
                                                        << control_points_.rows());
  MORTISE_CHECK(weights_.size() == expected, "expected " << expected
                                                         << " weights (one per control point), got "
                                                         << weights_.size());
  for (int a = 0; a < expected; ++a) {
    MORTISE_CHECK(control_points_.row(a).allFinite() &&
                      control_points_.row(a).cwiseAbs().maxCoeff() <= max_coordinate,
                  "control point " << a
                                   << " has a coordinate that is not a finite number of "
                                      "magnitude at most "
                                   << max_coordinate);
    MORTISE_CHECK(weights_[a] >= 1.0 / max_weight && weights_[a] <= max_weight,
                  "weight " << a << " is " << weights_[a]
                            << "; expected a number in [1e-100, 1e100]");
  }
}

NurbsPatch::NurbsPatch(std::vector<KnotVector> knot_vectors, ControlNet control_points)
    : NurbsPatch(std::move(knot_vectors), control_points,
                 Eigen::VectorXd::Ones(control_points.rows())) {}

NurbsPatch NurbsPatch::from_homogeneous(std::vector<KnotVector> knot_vectors,
                                        const HomogeneousNet& homogeneous) {
  const Eigen::VectorXd w = homogeneous.col(3);
  ControlNet points = homogeneous.leftCols<3>().array().colwise() / w.array();
  return NurbsPatch(std::move(knot_vectors), std::move(points), w);
}

int NurbsPatch::n_basis(int direction) const {
  return direction < parametric_dimension() ? knot_vectors_[direction].n_basis() : 1;
}

int NurbsPatch::n_elements() const {
  int n = 1;
  for (const KnotVector& kv : knot_vectors_)
    n *= kv.n_elements();
  return n;
}

int NurbsPatch::n_elements(int direction) const {
  return direction < parametric_dimension() ? knot_vectors_[direction].n_elements() : 1;
}

bool NurbsPatch::is_rational() const {
  return weights_.size() > 0 && (weights_.array() != weights_[0]).any();
}

HomogeneousNet NurbsPatch::homogeneous() const {
  HomogeneousNet pw(n_control_points(), 4);
  pw.leftCols<3>() = control_points_.array().colwise() * weights_.array();
  pw.col(3) = weights_;
  return pw;
}

bool NurbsPatch::operator==(const NurbsPatch& other) const {
  return knot_vectors_ == other.knot_vectors_ && control_points_ == other.control_points_ &&
         weights_ == other.weights_;
}

void nurbs_basis(const NurbsPatch& patch, const ParametricPoint& xi, int n_derivatives,
                 NurbsBasisValues& result) {
  MORTISE_ASSERT(n_derivatives >= 0 && n_derivatives <= 2);
  const int dim = patch.parametric_dimension();
  std::array<Eigen::Matrix<double, 3, max_degree + 1>, 3> univariate;
  std::array<int, 3> first_index{0, 0, 0};
  std::array<int, 3> n_local{1, 1, 1};
  for (int d = 0; d < 3; ++d) {
    univariate[d].setZero();
    if (d >= dim) {
      univariate[d](0, 0) = 1.0;
      continue;
    }
    const KnotVector& kv = patch.knot_vector(d);
    // Outside the domain: the end span's polynomial, extrapolated (A2.2 and A2.3 hold for any
    // u; contact masters are continued beyond the edges they share with another piece).
    const double u = xi[d];
    const int span = kv.find_span(u);
    const int p = kv.degree();
    Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<3>> ders(
        univariate[d].data(), n_derivatives + 1, p + 1, Eigen::OuterStride<3>(3));
    bspline_basis_derivatives(kv, span, u, n_derivatives, ders);
    first_index[d] = span - p;
    n_local[d] = p + 1;
  }
  const int n = n_local[0] * n_local[1] * n_local[2];
  result.indices.resize(n);
  result.values.resize(n);
  result.first.resize(n, dim);
  result.second.resize(n, dim * dim);

  // Tensor-product B-spline values and derivatives times weights: w_A N_A and its derivatives.
  double W = 0.0;
  Eigen::Vector3d dW = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ddW = Eigen::Matrix3d::Zero();
  const Eigen::VectorXd& weights = patch.weights();
  int a = 0;
  for (int k = 0; k < n_local[2]; ++k)
    for (int j = 0; j < n_local[1]; ++j)
      for (int i = 0; i < n_local[0]; ++i, ++a) {
        const std::array<int, 3> local{i, j, k};
        const int A = patch.index(first_index[0] + i, first_index[1] + j, first_index[2] + k);
        const double w = weights[A];
        result.indices[a] = A;
        // derivative order per direction: value(d, order)
        auto value = [&](int d, int order) { return univariate[d](order, local[d]); };
        const double N = value(0, 0) * value(1, 0) * value(2, 0);
        result.values[a] = w * N;
        W += w * N;
        if (n_derivatives >= 1) {
          for (int d = 0; d < dim; ++d) {
            double dN = 1.0;
            for (int e = 0; e < 3; ++e)
              dN *= value(e, e == d ? 1 : 0);
            result.first(a, d) = w * dN;
            dW[d] += w * dN;
          }
        }
        if (n_derivatives >= 2) {
          for (int d = 0; d < dim; ++d)
            for (int e = 0; e < dim; ++e) {
              double ddN = 1.0;
              for (int f = 0; f < 3; ++f)
                ddN *= value(f, (f == d) + (f == e));
              result.second(a, d * dim + e) = w * ddN;
              ddW(d, e) += w * ddN;
            }
        }
      }
  // Quotient rule: R = wN/W, R_d = (wN_d - R W_d)/W, R_de = (wN_de - R_d W_e - R_e W_d - R W_de)/W.
  const double inv_W = 1.0 / W;
  result.values *= inv_W;
  if (n_derivatives >= 1) {
    for (int d = 0; d < dim; ++d)
      result.first.col(d) = (result.first.col(d) - result.values * dW[d]) * inv_W;
  }
  if (n_derivatives >= 2) {
    for (int d = 0; d < dim; ++d)
      for (int e = 0; e < dim; ++e)
        result.second.col(d * dim + e) =
            (result.second.col(d * dim + e) - result.first.col(d) * dW[e] -
             result.first.col(e) * dW[d] - result.values * ddW(d, e)) *
            inv_W;
  }
}

NurbsBasisValues nurbs_basis(const NurbsPatch& patch, const ParametricPoint& xi,
                             int n_derivatives) {
  NurbsBasisValues result;
  nurbs_basis(patch, xi, n_derivatives, result);
  return result;
}

Eigen::Vector3d evaluate(const NurbsPatch& patch, const ParametricPoint& xi) {
  return evaluate_derivatives(patch, xi, 0).point;
}

PatchDerivatives evaluate_derivatives(const NurbsPatch& patch, const ParametricPoint& xi,
                                      int n_derivatives) {
  thread_local NurbsBasisValues basis;
  nurbs_basis(patch, xi, n_derivatives, basis);
  const int dim = patch.parametric_dimension();
  PatchDerivatives result;
  result.point.setZero();
  result.first.setZero(3, n_derivatives >= 1 ? dim : 0);
  result.second.setZero(3, n_derivatives >= 2 ? dim * dim : 0);
  const ControlNet& P = patch.control_points();
  for (int a = 0; a < static_cast<int>(basis.indices.size()); ++a) {
    const Eigen::Vector3d x = P.row(basis.indices[a]).transpose();
    result.point += basis.values[a] * x;
    if (n_derivatives >= 1)
      result.first += x * basis.first.row(a);
    if (n_derivatives >= 2)
      result.second += x * basis.second.row(a);
  }
  return result;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(const NurbsPatch& patch,
                                                  const ParametricPoint& xi) {
  return evaluate_derivatives(patch, xi, 1).first;
}

namespace {

/// New patch whose control point A' (first new direction fastest) is old control point source[A'].
NurbsPatch pick(const NurbsPatch& patch, std::vector<KnotVector> knot_vectors,
                const std::vector<int>& source) {
  const int n = static_cast<int>(source.size());
  ControlNet points(n, 3);
  Eigen::VectorXd weights(n);
  for (int a = 0; a < n; ++a) {
    points.row(a) = patch.control_points().row(source[a]);
    weights[a] = patch.weights()[source[a]];
  }
  return NurbsPatch(std::move(knot_vectors), std::move(points), std::move(weights));
}

KnotVector reversed(const KnotVector& kv) {
  std::vector<double> knots(kv.size());
  const double a = kv.first();
  const double b = kv.last();
  for (int i = 0; i < kv.size(); ++i)
    knots[i] = a + b - kv[kv.size() - 1 - i];
  return KnotVector(kv.degree(), std::move(knots));
}

/// Old control point indices for a new net given, per new direction, the old direction it runs
/// along and whether it runs backwards; fixed old directions keep the index in `fixed`.
std::vector<int> gather(const NurbsPatch& patch, const std::vector<int>& old_direction,
                        const std::vector<bool>& backwards, std::array<int, 3> fixed) {
  std::array<int, 3> counts{1, 1, 1};
  for (size_t k = 0; k < old_direction.size(); ++k)
    counts[k] = patch.n_basis(old_direction[k]);
  std::vector<int> source;
  source.reserve(counts[0] * counts[1] * counts[2]);
  for (int i2 = 0; i2 < counts[2]; ++i2)
    for (int i1 = 0; i1 < counts[1]; ++i1)
      for (int i0 = 0; i0 < counts[0]; ++i0) {
        const std::array<int, 3> new_index{i0, i1, i2};
        std::array<int, 3> old = fixed;
        for (size_t k = 0; k < old_direction.size(); ++k)
          old[old_direction[k]] = backwards[k] ? counts[k] - 1 - new_index[k] : new_index[k];
        source.push_back(patch.index(old[0], old[1], old[2]));
      }
  return source;
}

struct BoundaryLayout {
  std::vector<int> old_direction;
  std::vector<bool> backwards;
  std::array<int, 3> fixed{0, 0, 0};
};

BoundaryLayout boundary_layout(const NurbsPatch& patch, Side side) {
  const int dim = patch.parametric_dimension();
  const int d = side_direction(side);
  const bool is_max = side_is_max(side);
  MORTISE_CHECK(dim >= 2, "a curve has no boundary patches (its ends are points)");
  MORTISE_CHECK(d < dim, "side " << side_name(side) << " does not exist on a patch with " << dim
                                 << " parametric directions");
  BoundaryLayout layout;
  layout.fixed[d] = is_max ? patch.n_basis(d) - 1 : 0;
  if (dim == 3) {
    const int a = (d + 1) % 3;
    const int b = (d + 2) % 3;
    layout.old_direction = is_max ? std::vector<int>{a, b} : std::vector<int>{b, a};
    layout.backwards = {false, false};
  } else {
    layout.old_direction = {1 - d};
    layout.backwards = {(d == 0 && !is_max) || (d == 1 && is_max)};
  }
  return layout;
}

std::vector<KnotVector> layout_knots(const NurbsPatch& patch, const std::vector<int>& old_direction,
                                     const std::vector<bool>& backwards) {
  std::vector<KnotVector> knots;
  for (size_t k = 0; k < old_direction.size(); ++k) {
    const KnotVector& kv = patch.knot_vector(old_direction[k]);
    knots.push_back(backwards[k] ? reversed(kv) : kv);
  }
  return knots;
}

} // namespace

NurbsPatch permute_directions(const NurbsPatch& patch, const std::vector<int>& order) {
  const int dim = patch.parametric_dimension();
  MORTISE_CHECK(static_cast<int>(order.size()) == dim,
                "a permutation of " << dim << " directions needs " << dim << " entries");
  const std::vector<bool> backwards(dim, false);
  return pick(patch, layout_knots(patch, order, backwards), gather(patch, order, backwards, {}));
}

NurbsPatch reverse_direction(const NurbsPatch& patch, int direction) {
  const int dim = patch.parametric_dimension();
  std::vector<int> order(dim);
  std::vector<bool> backwards(dim, false);
  for (int d = 0; d < dim; ++d)
    order[d] = d;
  backwards[direction] = true;
  return pick(patch, layout_knots(patch, order, backwards), gather(patch, order, backwards, {}));
}

NurbsPatch fix_direction(const NurbsPatch& patch, int direction, int index) {
  const int dim = patch.parametric_dimension();
  MORTISE_CHECK(dim >= 2, "cannot fix the only direction of a curve");
  std::vector<int> order;
  for (int d = 0; d < dim; ++d)
    if (d != direction)
      order.push_back(d);
  const std::vector<bool> backwards(order.size(), false);
  std::array<int, 3> fixed{0, 0, 0};
  fixed[direction] = index;
  return pick(patch, layout_knots(patch, order, backwards), gather(patch, order, backwards, fixed));
}

std::vector<int> boundary_indices(const NurbsPatch& patch, Side side) {
  const BoundaryLayout layout = boundary_layout(patch, side);
  return gather(patch, layout.old_direction, layout.backwards, layout.fixed);
}

NurbsPatch boundary(const NurbsPatch& patch, Side side) {
  const BoundaryLayout layout = boundary_layout(patch, side);
  return pick(patch, layout_knots(patch, layout.old_direction, layout.backwards),
              gather(patch, layout.old_direction, layout.backwards, layout.fixed));
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const NurbsPatch& patch) {
  return {patch.control_points().colwise().minCoeff().transpose(),
          patch.control_points().colwise().maxCoeff().transpose()};
}

} // namespace mortise
