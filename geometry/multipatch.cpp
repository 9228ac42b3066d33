#include "geometry/multipatch.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mortise {

int MultiPatch::n_control_points() const {
  int n = 0;
  for (const NurbsPatch& p : patches)
    n += p.n_control_points();
  return n;
}

int MultiPatch::n_elements() const {
  int n = 0;
  for (const NurbsPatch& p : patches)
    n += p.n_elements();
  return n;
}

double model_size(const MultiPatch& multipatch) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  for (const NurbsPatch& p : multipatch.patches) {
    const auto [a, b] = bounding_box(p);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  return multipatch.patches.empty() ? 1.0 : (hi - lo).norm();
}

namespace {

bool same_knots(const KnotVector& a, const KnotVector& b, bool same_way, double tolerance) {
  if (a.degree() != b.degree() || a.size() != b.size())
    return false;
  const double scale_a = a.last() - a.first();
  const double scale_b = b.last() - b.first();
  for (int i = 0; i < a.size(); ++i) {
    const double ta = (a[i] - a.first()) / scale_a;
    const double tb =
        same_way ? (b[i] - b.first()) / scale_b : (b.last() - b[b.size() - 1 - i]) / scale_b;
    if (std::abs(ta - tb) > tolerance)
      return false;
  }
  return true;
}

} // namespace

bool is_conforming(const MultiPatch& multipatch, const Interface& interface, double tolerance) {
  const NurbsPatch& a = multipatch.patches[interface.first.patch];
  const NurbsPatch& b = multipatch.patches[interface.second.patch];
  const int dim = a.parametric_dimension();
  const int na = side_direction(interface.first.side);
  const int nb = side_direction(interface.second.side);
  if (b.parametric_dimension() != dim || interface.direction_map[na] != nb)
    return false;
  std::array<int, 3> count_a{1, 1, 1};
  for (int d = 0; d < dim; ++d) {
    if (d == na)
      continue;
    const int e = interface.direction_map[d];
    if (e < 0 || e >= dim || e == nb || a.n_basis(d) != b.n_basis(e))
      return false;
    if (!same_knots(a.knot_vector(d), b.knot_vector(e), interface.orientation[d], 1e-12))
      return false;
    count_a[d] = a.n_basis(d);
  }
  const int fixed_a = side_is_max(interface.first.side) ? a.n_basis(na) - 1 : 0;
  const int fixed_b = side_is_max(interface.second.side) ? b.n_basis(nb) - 1 : 0;
  for (int i2 = 0; i2 < count_a[2]; ++i2)
    for (int i1 = 0; i1 < count_a[1]; ++i1)
      for (int i0 = 0; i0 < count_a[0]; ++i0) {
        std::array<int, 3> ia{i0, i1, i2};
        ia[na] = fixed_a;
        std::array<int, 3> ib{0, 0, 0};
        ib[nb] = fixed_b;
        for (int d = 0; d < dim; ++d) {
          if (d == na)
            continue;
          const int e = interface.direction_map[d];
          ib[e] = interface.orientation[d] ? ia[d] : b.n_basis(e) - 1 - ia[d];
        }
        const int A = a.index(ia[0], ia[1], ia[2]);
        const int B = b.index(ib[0], ib[1], ib[2]);
        if ((a.control_points().row(A) - b.control_points().row(B)).norm() > tolerance ||
            std::abs(a.weights()[A] - b.weights()[B]) > 1e-12 * a.weights()[A])
          return false;
      }
  return true;
}

void check_multipatch(const MultiPatch& multipatch, double tolerance) {
  const int n = static_cast<int>(multipatch.patches.size());
  MORTISE_CHECK(n > 0, "the model has no patches");
  const int dim = multipatch.parametric_dimension();
  for (int p = 0; p < n; ++p)
    MORTISE_CHECK(multipatch.patches[p].parametric_dimension() == dim,
                  "patch " << p << " has " << multipatch.patches[p].parametric_dimension()
                           << " parametric directions; patch 0 has " << dim);
  MORTISE_CHECK(
      multipatch.patch_names.empty() || static_cast<int>(multipatch.patch_names.size()) == n,
      "there are " << multipatch.patch_names.size() << " patch names for " << n << " patches");
  auto check_side = [&](const PatchSide& s, const std::string& where) {
    MORTISE_CHECK(s.patch >= 0 && s.patch < n,
                  where << " names patch " << s.patch << "; the model has patches 0.." << n - 1);
    MORTISE_CHECK(side_direction(s.side) < dim, where << " names side " << side_name(s.side)
                                                      << ", which a patch with " << dim
                                                      << " directions does not have");
  };
  for (const auto& [name, sides] : multipatch.boundaries)
    for (const PatchSide& s : sides)
      check_side(s, "boundary \"" + name + "\"");
  for (size_t i = 0; i < multipatch.interfaces.size(); ++i) {
    const Interface& f = multipatch.interfaces[i];
    const std::string where = "interface " + std::to_string(i);
    check_side(f.first, where);
    check_side(f.second, where);
    MORTISE_CHECK(is_conforming(multipatch, f, tolerance),
                  where << " (patch " << f.first.patch << " " << side_name(f.first.side)
                        << " with patch " << f.second.patch << " " << side_name(f.second.side)
                        << ") is not conforming: the control points, weights or knots of the two "
                           "sides differ");
  }
}

std::vector<Interface> detect_interfaces(const MultiPatch& multipatch, double tolerance) {
  const int n = static_cast<int>(multipatch.patches.size());
  const int dim = multipatch.parametric_dimension();
  std::vector<PatchSide> taken;
  for (const Interface& f : multipatch.interfaces) {
    taken.push_back(f.first);
    taken.push_back(f.second);
  }
  auto is_taken = [&](const PatchSide& s) {
    return std::find(taken.begin(), taken.end(), s) != taken.end();
  };
  std::vector<Interface> found;
  for (int pa = 0; pa < n; ++pa)
    for (int sa = 1; sa <= 2 * dim; ++sa)
      for (int pb = pa; pb < n; ++pb)
        for (int sb = (pb == pa ? sa + 1 : 1); sb <= 2 * dim; ++sb) {
          const PatchSide a{pa, static_cast<Side>(sa)};
          const PatchSide b{pb, static_cast<Side>(sb)};
          if (is_taken(a) || is_taken(b))
            continue;
          const int na = side_direction(a.side);
          const int nb = side_direction(b.side);
          std::vector<int> tangential_a;
          std::vector<int> tangential_b;
          for (int d = 0; d < dim; ++d) {
            if (d != na)
              tangential_a.push_back(d);
            if (d != nb)
              tangential_b.push_back(d);
          }
          // Try every assignment of b's tangential directions to a's, and every orientation.
          bool matched = false;
          do {
            for (int flips = 0; flips < (1 << tangential_a.size()) && !matched; ++flips) {
              Interface f{a, b, {0, 1, 2}, {true, true, true}};
              f.direction_map[na] = nb;
              f.orientation[na] = side_is_max(a.side) != side_is_max(b.side);
              for (size_t k = 0; k < tangential_a.size(); ++k) {
                f.direction_map[tangential_a[k]] = tangential_b[k];
                f.orientation[tangential_a[k]] = !(flips & (1 << k));
              }
              if (is_conforming(multipatch, f, tolerance)) {
                found.push_back(f);
                taken.push_back(a);
                taken.push_back(b);
                matched = true;
              }
            }
          } while (!matched && std::next_permutation(tangential_b.begin(), tangential_b.end()));
        }
  return found;
}

std::vector<std::vector<int>> global_control_points(const MultiPatch& multipatch, int& n_global) {
  const int n_patches = static_cast<int>(multipatch.patches.size());
  std::vector<int> offset(n_patches + 1, 0);
  for (int p = 0; p < n_patches; ++p)
    offset[p + 1] = offset[p] + multipatch.patches[p].n_control_points();
  std::vector<int> parent(offset.back());
  for (int a = 0; a < offset.back(); ++a)
    parent[a] = a;
  auto root = [&](int a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]];
    return a;
  };
  const int dim = multipatch.parametric_dimension();
  for (const Interface& f : multipatch.interfaces) {
    const NurbsPatch& a = multipatch.patches[f.first.patch];
    const NurbsPatch& b = multipatch.patches[f.second.patch];
    const int na = side_direction(f.first.side);
    const int nb = side_direction(f.second.side);
    std::array<int, 3> count{1, 1, 1};
    for (int d = 0; d < dim; ++d)
      if (d != na)
        count[d] = a.n_basis(d);
    for (int i2 = 0; i2 < count[2]; ++i2)
      for (int i1 = 0; i1 < count[1]; ++i1)
        for (int i0 = 0; i0 < count[0]; ++i0) {
          std::array<int, 3> ia{i0, i1, i2};
          ia[na] = side_is_max(f.first.side) ? a.n_basis(na) - 1 : 0;
          std::array<int, 3> ib{0, 0, 0};
          ib[nb] = side_is_max(f.second.side) ? b.n_basis(nb) - 1 : 0;
          for (int d = 0; d < dim; ++d)
            if (d != na)
              ib[f.direction_map[d]] =
                  f.orientation[d] ? ia[d] : b.n_basis(f.direction_map[d]) - 1 - ia[d];
          const int ra = root(offset[f.first.patch] + a.index(ia[0], ia[1], ia[2]));
          const int rb = root(offset[f.second.patch] + b.index(ib[0], ib[1], ib[2]));
          parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  // Welding: control points on a side of their patch that coincide with another such point (a
  // collapsed pole or edge, a seam, patches that meet) are one point.
  const double tolerance = std::max(1e-300, 1e-10 * model_size(multipatch));
  std::map<std::array<long long, 3>, int> first_at;
  for (int p = 0; p < n_patches; ++p) {
    const NurbsPatch& patch = multipatch.patches[p];
    for (int a = 0; a < patch.n_control_points(); ++a) {
      const int n0 = patch.n_basis(0), n1 = dim > 1 ? patch.n_basis(1) : 1;
      const std::array<int, 3> ijk{a % n0, (a / n0) % n1, a / (n0 * n1)};
      bool on_side = false;
      for (int d = 0; d < dim; ++d)
        on_side = on_side || ijk[d] == 0 || ijk[d] == patch.n_basis(d) - 1;
      if (!on_side)
        continue;
      std::array<long long, 3> cell;
      for (int i = 0; i < 3; ++i)
        cell[i] = std::llround(patch.control_points()(a, i) / tolerance);
      const auto [it, inserted] = first_at.emplace(cell, offset[p] + a);
      if (!inserted) {
        const int ra = root(it->second), rb = root(offset[p] + a);
        parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  std::vector<int> number(offset.back(), -1);
  n_global = 0;
  std::vector<std::vector<int>> result(n_patches);
  for (int p = 0; p < n_patches; ++p)
    for (int a = 0; a < multipatch.patches[p].n_control_points(); ++a) {
      const int r = root(offset[p] + a);
      if (number[r] < 0)
        number[r] = n_global++;
      result[p].push_back(number[r]);
    }
  return result;
}

std::vector<PatchSide> free_sides(const MultiPatch& multipatch) {
  std::vector<PatchSide> result;
  const int dim = multipatch.parametric_dimension();
  for (int p = 0; p < static_cast<int>(multipatch.patches.size()); ++p)
    for (int s = 1; s <= 2 * dim; ++s) {
      const PatchSide side{p, static_cast<Side>(s)};
      bool in_interface = false;
      for (const Interface& f : multipatch.interfaces)
        in_interface = in_interface || f.first == side || f.second == side;
      if (!in_interface)
        result.push_back(side);
    }
  return result;
}

int orientation(const NurbsPatch& patch) {
  if (patch.parametric_dimension() != 3)
    return 1;
  std::array<std::vector<double>, 3> samples;
  for (int d = 0; d < 3; ++d) {
    const std::vector<double> breaks = patch.knot_vector(d).unique_knots();
    for (std::size_t e = 0; e + 1 < breaks.size(); ++e)
      for (const double t : {0.1, 0.5, 0.9})
        samples[d].push_back(breaks[e] + t * (breaks[e + 1] - breaks[e]));
  }
  int positive = 0, negative = 0, total = 0;
  for (const double w : samples[2])
    for (const double v : samples[1])
      for (const double u : samples[0]) {
        const Eigen::Matrix3d J = jacobian(patch, {u, v, w});
        const double det = J.determinant();
        positive += det > 0;
        negative += det < 0;
        ++total;
      }
  return positive == total ? 1 : (negative == total ? -1 : 0);
}

std::vector<int> reorient_left_handed(MultiPatch& multipatch) {
  std::vector<int> reversed;
  for (std::size_t p = 0; p < multipatch.patches.size(); ++p)
    if (orientation(multipatch.patches[p]) < 0) {
      multipatch.patches[p] = reverse_direction(multipatch.patches[p], 2);
      reversed.push_back(static_cast<int>(p));
    }
  auto swap_w = [](Side side) {
    return side == Side::w_min ? Side::w_max : (side == Side::w_max ? Side::w_min : side);
  };
  auto is_reversed = [&](int patch) {
    return std::find(reversed.begin(), reversed.end(), patch) != reversed.end();
  };
  for (auto& [name, sides] : multipatch.boundaries)
    for (PatchSide& s : sides)
      if (is_reversed(s.patch))
        s.side = swap_w(s.side);
  for (Interface& f : multipatch.interfaces) {
    // orientation[d]: whether direction d of the first and direction_map[d] of the second run
    // the same way; reversing w of either patch flips the entry that involves its w.
    if (is_reversed(f.first.patch)) {
      f.first.side = swap_w(f.first.side);
      f.orientation[2] = !f.orientation[2];
    }
    if (is_reversed(f.second.patch)) {
      f.second.side = swap_w(f.second.side);
      for (int d = 0; d < 3; ++d)
        if (f.direction_map[d] == 2)
          f.orientation[d] = !f.orientation[d];
    }
  }
  return reversed;
}

} // namespace mortise
