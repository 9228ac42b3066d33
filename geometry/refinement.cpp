#include "geometry/refinement.hpp"

#include "core/error.hpp"
#include "geometry/bspline_basis.hpp"

#include <algorithm>
#include <cmath>

namespace mortise {
namespace {

using Fibers = Eigen::MatrixXd;

/// Homogeneous net rearranged as a matrix whose row i holds every control point with tensor index
/// i in `direction` (4 homogeneous coordinates each): each column is one coordinate of one curve.
Fibers fibers_along(const NurbsPatch& patch, int direction) {
  const HomogeneousNet pw = patch.homogeneous();
  const int n = patch.n_basis(direction);
  const int n_curves = patch.n_control_points() / n;
  Fibers fibers(n, 4 * n_curves);
  const std::array<int, 3> counts{patch.n_basis(0), patch.n_basis(1), patch.n_basis(2)};
  for (int i2 = 0; i2 < counts[2]; ++i2)
    for (int i1 = 0; i1 < counts[1]; ++i1)
      for (int i0 = 0; i0 < counts[0]; ++i0) {
        const std::array<int, 3> idx{i0, i1, i2};
        // curve number: the tensor index with `direction` removed, first remaining fastest
        int curve = 0;
        int stride = 1;
        for (int d = 0; d < 3; ++d) {
          if (d == direction)
            continue;
          curve += idx[d] * stride;
          stride *= counts[d];
        }
        fibers.block<1, 4>(idx[direction], 4 * curve) = pw.row(patch.index(i0, i1, i2));
      }
  return fibers;
}

/// Inverse of fibers_along for a patch whose knot vector in `direction` was replaced.
NurbsPatch patch_from_fibers(const NurbsPatch& patch, int direction, KnotVector new_knots,
                             const Fibers& fibers) {
  std::vector<KnotVector> knot_vectors = patch.knot_vectors();
  knot_vectors[direction] = std::move(new_knots);
  std::array<int, 3> counts{patch.n_basis(0), patch.n_basis(1), patch.n_basis(2)};
  counts[direction] = static_cast<int>(fibers.rows());
  HomogeneousNet pw(counts[0] * counts[1] * counts[2], 4);
  int a = 0;
  for (int i2 = 0; i2 < counts[2]; ++i2)
    for (int i1 = 0; i1 < counts[1]; ++i1)
      for (int i0 = 0; i0 < counts[0]; ++i0, ++a) {
        const std::array<int, 3> idx{i0, i1, i2};
        int curve = 0;
        int stride = 1;
        for (int d = 0; d < 3; ++d) {
          if (d == direction)
            continue;
          curve += idx[d] * stride;
          stride *= counts[d];
        }
        pw.row(a) = fibers.block<1, 4>(idx[direction], 4 * curve);
      }
  return NurbsPatch::from_homogeneous(std::move(knot_vectors), pw);
}

void check_direction(const NurbsPatch& patch, int direction) {
  MORTISE_CHECK(direction >= 0 && direction < patch.parametric_dimension(),
                "direction " << direction << " does not exist on a patch with "
                             << patch.parametric_dimension() << " parametric directions");
}

/// A5.4 (RefineKnotVectCurve) on the rows of Pw: inserts the sorted knots X into U.
std::pair<std::vector<double>, Fibers>
refine_knot_vector_curve(const KnotVector& kv, const Fibers& Pw, const std::vector<double>& X) {
  const int p = kv.degree();
  const std::span<const double> U = kv.knots();
  const int n = kv.n_basis() - 1; // last control point index, as in the book
  const int m = n + p + 1;
  const int r = static_cast<int>(X.size()) - 1;
  const int a = kv.find_span(X[0]);
  const int b = kv.find_span(X[r]) + 1;
  Fibers Qw(Pw.rows() + r + 1, Pw.cols());
  std::vector<double> Ubar(U.size() + r + 1);
  for (int j = 0; j <= a - p; ++j)
    Qw.row(j) = Pw.row(j);
  for (int j = b - 1; j <= n; ++j)
    Qw.row(j + r + 1) = Pw.row(j);
  for (int j = 0; j <= a; ++j)
    Ubar[j] = U[j];
  for (int j = b + p; j <= m; ++j)
    Ubar[j + r + 1] = U[j];
  int i = b + p - 1;
  int k = b + p + r;
  for (int j = r; j >= 0; --j) {
    while (X[j] <= U[i] && i > a) {
      Qw.row(k - p - 1) = Pw.row(i - p - 1);
      Ubar[k] = U[i];
      --k;
      --i;
    }
    Qw.row(k - p - 1) = Qw.row(k - p);
    for (int l = 1; l <= p; ++l) {
      const int ind = k - p + l;
      double alpha = Ubar[k + l] - X[j];
      if (alpha == 0.0) {
        Qw.row(ind - 1) = Qw.row(ind);
      } else {
        alpha /= Ubar[k + l] - U[i - p + l];
        Qw.row(ind - 1) = alpha * Qw.row(ind - 1) + (1.0 - alpha) * Qw.row(ind);
      }
    }
    Ubar[k] = X[j];
    --k;
  }
  return {std::move(Ubar), std::move(Qw)};
}

/// A5.1 (CurveKnotIns) on the rows of Pw: inserts u r times.
std::pair<std::vector<double>, Fibers> insert_knot_curve(const KnotVector& kv, const Fibers& Pw,
                                                         double u, int r) {
  const int p = kv.degree();
  const std::span<const double> UP = kv.knots();
  const int np = kv.n_basis() - 1;
  const int mp = np + p + 1;
  const int k = kv.find_span(u);
  const int s = kv.multiplicity(u);
  std::vector<double> UQ(UP.size() + r);
  Fibers Qw(Pw.rows() + r, Pw.cols());
  Fibers Rw(p + 1, Pw.cols());
  for (int i = 0; i <= k; ++i)
    UQ[i] = UP[i];
  for (int i = 1; i <= r; ++i)
    UQ[k + i] = u;
  for (int i = k + 1; i <= mp; ++i)
    UQ[i + r] = UP[i];
  for (int i = 0; i <= k - p; ++i)
    Qw.row(i) = Pw.row(i);
  for (int i = k - s; i <= np; ++i)
    Qw.row(i + r) = Pw.row(i);
  for (int i = 0; i <= p - s; ++i)
    Rw.row(i) = Pw.row(k - p + i);
  int L = 0;
  for (int j = 1; j <= r; ++j) {
    L = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (u - UP[L + i]) / (UP[i + k + 1] - UP[L + i]);
      Rw.row(i) = alpha * Rw.row(i + 1) + (1.0 - alpha) * Rw.row(i);
    }
    Qw.row(L) = Rw.row(0);
    Qw.row(k + r - j - s) = Rw.row(p - j - s);
  }
  for (int i = L + 1; i < k - s; ++i)
    Qw.row(i) = Rw.row(i - L);
  return {std::move(UQ), std::move(Qw)};
}

double binomial(int n, int k) {
  double result = 1.0;
  for (int i = 1; i <= k; ++i)
    result = result * (n - k + i) / i;
  return result;
}

/// A5.9 (DegreeElevateCurve) on the rows of Pw: raises the degree by t.
std::pair<std::vector<double>, Fibers> elevate_degree_curve(const KnotVector& kv, const Fibers& Pw,
                                                            int t) {
  const int p = kv.degree();
  const std::span<const double> U = kv.knots();
  const int n = kv.n_basis() - 1;
  const int m = n + p + 1;
  const int ph = p + t;
  const int ph2 = ph / 2;
  const int n_cols = static_cast<int>(Pw.cols());
  const int n_unique_interior = static_cast<int>(kv.unique_knots().size()) - 2;

  // Bezier degree elevation coefficients.
  Eigen::MatrixXd bezalfs = Eigen::MatrixXd::Zero(ph + 1, p + 1);
  bezalfs(0, 0) = 1.0;
  bezalfs(ph, p) = 1.0;
  for (int i = 1; i <= ph2; ++i) {
    const double inv = 1.0 / binomial(ph, i);
    const int mpi = std::min(p, i);
    for (int j = std::max(0, i - t); j <= mpi; ++j)
      bezalfs(i, j) = inv * binomial(p, j) * binomial(t, i - j);
  }
  for (int i = ph2 + 1; i <= ph - 1; ++i) {
    const int mpi = std::min(p, i);
    for (int j = std::max(0, i - t); j <= mpi; ++j)
      bezalfs(i, j) = bezalfs(ph - i, p - j);
  }

  const int n_new = (n + 1) + t * (n_unique_interior + 1);
  Fibers Qw = Fibers::Zero(n_new, n_cols);
  std::vector<double> Uh(n_new + ph + 1);
  Fibers bpts(p + 1, n_cols);
  Fibers ebpts(ph + 1, n_cols);
  Fibers next_bpts(std::max(p - 1, 1), n_cols);
  std::vector<double> alfs(std::max(p - 1, 1));

  int mh = ph;
  int kind = ph + 1;
  int r = -1;
  int a = p;
  int b = p + 1;
  int cind = 1;
  double ua = U[0];
  Qw.row(0) = Pw.row(0);
  for (int i = 0; i <= ph; ++i)
    Uh[i] = ua;
  for (int i = 0; i <= p; ++i)
    bpts.row(i) = Pw.row(i);
  while (b < m) {
    int i = b;
    while (b < m && U[b] == U[b + 1])
      ++b;
    const int mul = b - i + 1;
    mh = mh + mul + t;
    const double ub = U[b];
    const int oldr = r;
    r = p - mul;
    const int lbz = oldr > 0 ? (oldr + 2) / 2 : 1;
    const int rbz = r > 0 ? ph - (r + 1) / 2 : ph;
    if (r > 0) { // insert knot ub r times to get the Bezier segment
      const double numer = ub - ua;
      for (int k = p; k > mul; --k)
        alfs[k - mul - 1] = numer / (U[a + k] - ua);
      for (int j = 1; j <= r; ++j) {
        const int save = r - j;
        const int s = mul + j;
        for (int k = p; k >= s; --k)
          bpts.row(k) = alfs[k - s] * bpts.row(k) + (1.0 - alfs[k - s]) * bpts.row(k - 1);
        next_bpts.row(save) = bpts.row(p);
      }
    }
    for (int ii = lbz; ii <= ph; ++ii) { // degree elevate the Bezier segment
      ebpts.row(ii).setZero();
      const int mpi = std::min(p, ii);
      for (int j = std::max(0, ii - t); j <= mpi; ++j)
        ebpts.row(ii) += bezalfs(ii, j) * bpts.row(j);
    }
    if (oldr > 1) { // remove knot ua oldr times
      int first = kind - 2;
      int last = kind;
      const double den = ub - ua;
      const double bet = (ub - Uh[kind - 1]) / den;
      for (int tr = 1; tr < oldr; ++tr) {
        int ii = first;
        int j = last;
        int kj = j - kind + 1;
        while (j - ii > tr) {
          if (ii < cind) {
            const double alf = (ub - Uh[ii]) / (ua - Uh[ii]);
            Qw.row(ii) = alf * Qw.row(ii) + (1.0 - alf) * Qw.row(ii - 1);
          }
          if (j >= lbz) {
            if (j - tr <= kind - ph + oldr) {
              const double gam = (ub - Uh[j - tr]) / den;
              ebpts.row(kj) = gam * ebpts.row(kj) + (1.0 - gam) * ebpts.row(kj + 1);
            } else {
              ebpts.row(kj) = bet * ebpts.row(kj) + (1.0 - bet) * ebpts.row(kj + 1);
            }
          }
          ++ii;
          --j;
          --kj;
        }
        --first;
        ++last;
      }
    }
    if (a != p) // load the knot ua
      for (int ii = 0; ii < ph - oldr; ++ii)
        Uh[kind++] = ua;
    for (int j = lbz; j <= rbz; ++j) // load control points into Qw
      Qw.row(cind++) = ebpts.row(j);
    if (b < m) { // set up for the next pass
      for (int j = 0; j < r; ++j)
        bpts.row(j) = next_bpts.row(j);
      for (int j = r; j <= p; ++j)
        bpts.row(j) = Pw.row(b - p + j);
      a = b;
      ++b;
      ua = ub;
    } else {
      for (int ii = 0; ii <= ph; ++ii)
        Uh[kind + ii] = ub;
    }
  }
  MORTISE_ASSERT(mh - ph == n_new);
  (void)mh;
  return {std::move(Uh), std::move(Qw)};
}

} // namespace

NurbsPatch insert_knot(const NurbsPatch& patch, int direction, double u, int times) {
  check_direction(patch, direction);
  const KnotVector& kv = patch.knot_vector(direction);
  MORTISE_CHECK(times >= 0, "cannot insert a knot " << times << " times");
  if (times == 0)
    return patch;
  MORTISE_CHECK(u > kv.first() && u < kv.last(), "knot " << u << " lies outside the interior ("
                                                         << kv.first() << ", " << kv.last()
                                                         << ") of direction " << direction);
  MORTISE_CHECK(kv.multiplicity(u) + times <= kv.degree(),
                "inserting knot " << u << " " << times << " times would give it multiplicity "
                                  << kv.multiplicity(u) + times << " > degree " << kv.degree());
  auto [knots, fibers] = insert_knot_curve(kv, fibers_along(patch, direction), u, times);
  return patch_from_fibers(patch, direction, KnotVector(kv.degree(), std::move(knots)), fibers);
}

NurbsPatch insert_knots(const NurbsPatch& patch, int direction, std::vector<double> knots) {
  check_direction(patch, direction);
  if (knots.empty())
    return patch;
  const KnotVector& kv = patch.knot_vector(direction);
  std::sort(knots.begin(), knots.end());
  for (size_t i = 0; i < knots.size(); ++i) {
    const double u = knots[i];
    MORTISE_CHECK(u > kv.first() && u < kv.last(), "knot " << u << " lies outside the interior ("
                                                           << kv.first() << ", " << kv.last()
                                                           << ") of direction " << direction);
    const int added = static_cast<int>(std::count(knots.begin(), knots.end(), u));
    MORTISE_CHECK(kv.multiplicity(u) + added <= kv.degree(),
                  "inserting knot " << u << " would give it multiplicity "
                                    << kv.multiplicity(u) + added << " > degree " << kv.degree()
                                    << " in direction " << direction);
  }
  auto [new_knots, fibers] = refine_knot_vector_curve(kv, fibers_along(patch, direction), knots);
  return patch_from_fibers(patch, direction, KnotVector(kv.degree(), std::move(new_knots)), fibers);
}

Eigen::MatrixXd knot_insertion_matrix(const KnotVector& kv, std::vector<double> knots,
                                      KnotVector* refined) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(kv.n_basis(), kv.n_basis());
  if (knots.empty()) {
    if (refined)
      *refined = kv;
    return identity;
  }
  std::sort(knots.begin(), knots.end());
  auto [new_knots, T] = refine_knot_vector_curve(kv, identity, knots);
  if (refined)
    *refined = KnotVector(kv.degree(), std::move(new_knots));
  return T;
}

std::vector<double> uniform_split_knots(const KnotVector& kv, int n_splits) {
  MORTISE_CHECK(n_splits >= 1, "cannot split a span into " << n_splits << " parts");
  std::vector<double> knots;
  const std::vector<double> unique = kv.unique_knots();
  for (size_t e = 0; e + 1 < unique.size(); ++e)
    for (int s = 1; s < n_splits; ++s)
      knots.push_back(unique[e] + (unique[e + 1] - unique[e]) * s / n_splits);
  return knots;
}

NurbsPatch refine_uniformly(const NurbsPatch& patch, int direction, int n_splits) {
  check_direction(patch, direction);
  return insert_knots(patch, direction,
                      uniform_split_knots(patch.knot_vector(direction), n_splits));
}

NurbsPatch elevate_degree(const NurbsPatch& patch, int direction, int t) {
  check_direction(patch, direction);
  MORTISE_CHECK(t >= 0, "cannot elevate the degree by " << t);
  if (t == 0)
    return patch;
  const KnotVector& kv = patch.knot_vector(direction);
  MORTISE_CHECK(kv.degree() + t <= max_degree, "elevating degree " << kv.degree() << " by " << t
                                                                   << " exceeds the maximum degree "
                                                                   << max_degree);
  auto [knots, fibers] = elevate_degree_curve(kv, fibers_along(patch, direction), t);
  return patch_from_fibers(patch, direction, KnotVector(kv.degree() + t, std::move(knots)), fibers);
}

NurbsPatch refine(const NurbsPatch& patch, int direction, int t, const std::vector<double>& knots,
                  RefinementOrder order) {
  if (order == RefinementOrder::elevate_then_insert)
    return insert_knots(elevate_degree(patch, direction, t), direction, knots);
  return elevate_degree(insert_knots(patch, direction, knots), direction, t);
}

void check_grading(const Grading& grading) {
  const int n = grading.n_elements;
  MORTISE_CHECK(n >= 1, "a grading needs at least one element, got " << n);
  if (grading.law == Grading::Law::piecewise_uniform) {
    const double f = grading.fraction_elements;
    const double l = grading.fraction_length;
    MORTISE_CHECK(f > 0.0 && f < 1.0,
                  "the fraction of elements " << f << " must lie strictly between 0 and 1");
    MORTISE_CHECK(l > 0.0 && l < 1.0,
                  "the fraction of length " << l << " must lie strictly between 0 and 1");
    const long n_fine = std::lround(f * n);
    MORTISE_CHECK(n_fine >= 1 && n_fine < n, "a grading of " << n << " elements with fraction " << f
                                                             << " leaves a zone without "
                                                                "elements; use more elements");
    // the two zones' element lengths l / n_fine and (1 - l) / (n - n_fine)
    const double fine = l / static_cast<double>(n_fine);
    const double coarse = (1.0 - l) / static_cast<double>(n - n_fine);
    MORTISE_CHECK(std::min(fine, coarse) >= 1e-12 * std::max(fine, coarse),
                  "a grading of " << n << " elements with fractions " << f << " and " << l
                                  << " makes elements 1e12 times smaller than others");
  } else {
    const double r = grading.ratio;
    MORTISE_CHECK(r > 0.0 && std::isfinite(r), "the geometric ratio " << r << " must be positive");
    // the smallest element is r^-(n-1) (r > 1) or r^(n-1) (r < 1) of the largest
    MORTISE_CHECK((n - 1) * std::abs(std::log10(r)) <= 12.0,
                  "a geometric grading of " << n << " elements with ratio " << r
                                            << " makes elements more than 1e12 times smaller "
                                               "than others");
  }
}

std::vector<double> graded_knots(double a, double b, const Grading& grading) {
  check_grading(grading);
  const int n = grading.n_elements;
  std::vector<double> sizes; // element lengths from the refined side on, fractions of b - a
  if (grading.law == Grading::Law::piecewise_uniform) {
    const double l = grading.fraction_length;
    const int n_fine = static_cast<int>(std::lround(grading.fraction_elements * n));
    sizes.assign(n_fine, l / n_fine);
    sizes.insert(sizes.end(), n - n_fine, (1.0 - l) / (n - n_fine));
  } else {
    double size = 1.0;
    for (int e = 0; e < n; ++e, size *= grading.ratio)
      sizes.push_back(size);
    double total = 0.0;
    for (const double s : sizes)
      total += s;
    for (double& s : sizes)
      s /= total;
  }
  std::vector<double> knots;
  double position = 0.0;
  for (int e = 0; e + 1 < n; ++e) {
    position += sizes[e];
    knots.push_back(grading.toward_max ? b - (b - a) * position : a + (b - a) * position);
  }
  std::sort(knots.begin(), knots.end());
  return knots;
}

NurbsPatch grade(const NurbsPatch& patch, int direction, const Grading& grading) {
  check_direction(patch, direction);
  const KnotVector& kv = patch.knot_vector(direction);
  std::vector<double> knots;
  for (const double u : graded_knots(kv.first(), kv.last(), grading))
    if (kv.multiplicity(u) == 0)
      knots.push_back(u);
  return insert_knots(patch, direction, knots);
}

} // namespace mortise
