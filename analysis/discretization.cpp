#include "analysis/discretization.hpp"

#include "core/error.hpp"
#include "geometry/bezier_extraction.hpp"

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

namespace {

/// The rows of X of the given nodes: (n_local x 3).
Eigen::MatrixXd node_coordinates(const ControlNet& X, const std::vector<int>& nodes) {
  Eigen::MatrixXd Xe(nodes.size(), 3);
  for (std::size_t a = 0; a < nodes.size(); ++a)
    Xe.row(a) = X.row(nodes[a]);
  return Xe;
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
  BasisValues v = basis_values(g.basis, tensor_gauss_rule(3, n),
                               update_values | update_gradients | update_measure | update_points,
                               node_coordinates(X, g.nodes));
  g.values = std::move(v.values);
  g.gradients = std::move(v.gradients);
  g.weights = std::move(v.measure);
  g.points = std::move(v.points);
  return g;
}

FaceGeometry face_geometry(std::vector<int> nodes, LocalBasis basis, int element,
                           const ControlNet& X, QuadratureChoice choice) {
  FaceGeometry g;
  g.nodes = std::move(nodes);
  g.basis = std::move(basis);
  g.element = element;
  const TensorRule rule = tensor_gauss_rule(2, {quadrature_points(choice, g.basis.degree[0]),
                                                quadrature_points(choice, g.basis.degree[1]), 1});
  BasisValues v = basis_values(
      g.basis, rule, update_values | update_parametric_derivatives | update_normals | update_points,
      node_coordinates(X, g.nodes));
  g.values = std::move(v.values);
  g.derivatives = std::move(v.parametric);
  g.normals = std::move(v.normals);
  g.points = std::move(v.points);
  g.gauss_weights.resize(rule.n_points());
  for (int q = 0; q < rule.n_points(); ++q)
    g.gauss_weights[q] = rule.weight(q);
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
