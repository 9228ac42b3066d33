#pragma once
// A surface patch cut at its C0 lines into C1 pieces (the master surfaces project on each piece
// as a whole).

#include "geometry/nurbs_patch.hpp"

#include <utility>
#include <vector>

namespace mortise {

/// The C1 pieces of a surface patch with, per piece, the surface control point of each of its
/// control points: the patch cut at every interior knot of multiplicity >= p. A piece's knot
/// vector is the patch's clipped to the piece, its ends repeated p + 1 times; its functions are
/// the patch's functions restricted to it (a C0 knot needs no new control points).
std::vector<std::pair<NurbsPatch, std::vector<int>>> c1_pieces(const NurbsPatch& surface);

} // namespace mortise
