#pragma once
// Exact refinement of NURBS patches (formulation.md sect. 1). Every function returns a new patch
// that describes the same geometry to round-off; all of them work in homogeneous coordinates
// (w x, w y, w z, w), one parametric direction at a time.

#include "geometry/nurbs_patch.hpp"

#include <span>
#include <vector>

namespace mortise {

/// Inserts the knot u `times` times in `direction`. The NURBS Book A5.1.
/// u must lie strictly inside the domain and end with multiplicity <= degree.
NurbsPatch insert_knot(const NurbsPatch& patch, int direction, double u, int times = 1);

/// Inserts all of `knots` (any order, repeats allowed) in `direction`. The NURBS Book A5.4.
NurbsPatch insert_knots(const NurbsPatch& patch, int direction, std::vector<double> knots);

/// The matrix T (n_new x n) of inserting `knots` into kv: new control points = T * old ones,
/// equivalently old basis function i = sum_j T(j, i) new basis function j. A5.4 applied to the
/// identity.
Eigen::MatrixXd knot_insertion_matrix(const KnotVector& kv, std::vector<double> knots,
                                      KnotVector* refined = nullptr);

/// Splits every non-zero span of `direction` into n_splits equal spans (uniform h-refinement).
NurbsPatch refine_uniformly(const NurbsPatch& patch, int direction, int n_splits);

/// Raises the degree of `direction` by t >= 0, keeping the continuity at every existing knot
/// (each unique knot's multiplicity grows by t). The NURBS Book A5.9.
NurbsPatch elevate_degree(const NurbsPatch& patch, int direction, int t);

/// How to combine order elevation and knot insertion in one direction.
enum class RefinementOrder {
  elevate_then_insert, ///< k-refinement: the new knots carry continuity C^{p+t-1}
  insert_then_elevate  ///< classical h- then p-refinement: the new knots carry C^{p-1}
};

/// Elevates by t and inserts `knots` in the given order. With elevate_then_insert this is
/// k-refinement (Cottrell, Hughes, Bazilevs 2009, sect. 2.1.4).
NurbsPatch refine(const NurbsPatch& patch, int direction, int t, const std::vector<double>& knots,
                  RefinementOrder order = RefinementOrder::elevate_then_insert);

/// The interior knots that split every non-zero span of kv into n_splits equal spans.
std::vector<double> uniform_split_knots(const KnotVector& kv, int n_splits);

/// A knot distribution law on a parametric interval (knot redistribution, formulation.md sect. 1).
struct Grading {
  enum class Law {
    /// fraction_elements of the n_elements in fraction_length of the interval next to the chosen
    /// side, uniform inside each of the two zones (the paper's Hertz mesh: 75% in 10%).
    piecewise_uniform,
    /// element lengths growing by `ratio` from one element to the next, away from the chosen side.
    geometric
  };
  Law law = Law::piecewise_uniform;
  bool toward_max = false; ///< refine next to the max side of the interval instead of the min side
  int n_elements = 1;
  double fraction_elements = 0.75;
  double fraction_length = 0.1;
  double ratio = 1.0;
};

/// Throws naming what is wrong unless the law makes n_elements elements of positive length, none
/// less than 1e-12 of the largest (O(1): no knot is computed).
void check_grading(const Grading& grading);

/// The n_elements - 1 interior knots of the grading law on [a, b], increasing (check_grading
/// first).
std::vector<double> graded_knots(double a, double b, const Grading& grading);

/// Inserts the graded knots of `grading` into `direction` (knots already present are not
/// inserted again).
NurbsPatch grade(const NurbsPatch& patch, int direction, const Grading& grading);

} // namespace mortise
