#pragma once
// The refinement requested by `mortise refine` and by scene files, parsed from strings such as
// "u=2", "2" (every direction) or "v=max:20:0.75:0.1", and applied to a multipatch.

#include "geometry/multipatch.hpp"
#include "geometry/refinement.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mortise {

struct DirectionRefinement {
  int elevate = 0;                ///< degree elevation t
  std::optional<Grading> grading; ///< knot redistribution
  std::vector<double> knots;      ///< explicit knots to insert
  int split = 1;                  ///< split every span into this many
};

struct RefinementOptions {
  std::array<DirectionRefinement, 3> directions;
  RefinementOrder order = RefinementOrder::elevate_then_insert;
};

/// Parses the option values; throws mortise::Error naming the option and the value.
RefinementOptions parse_refinement_options(const std::vector<std::string>& elevate,
                                           const std::vector<std::string>& split,
                                           const std::vector<std::string>& insert,
                                           const std::vector<std::string>& grade,
                                           const std::string& order);

/// Applies the refinement to every patch, direction by direction: elevation, then grading, then
/// the explicit knots, then the uniform split of every span (elevation last with
/// insert_then_elevate). Throws if the result breaks a conforming interface.
/// Throws before it starts if the result would have more than refinement_limit() control points.
MultiPatch apply_refinement(const MultiPatch& multipatch, const RefinementOptions& options);

/// The most control points a refinement may make (default 1e8, about 3 GiB of coordinates and
/// weights): the process-wide bound that `refine --max-control-points` and `analyze
/// --max-control-points` change (and the fuzz targets lower).
double& refinement_limit();

} // namespace mortise
