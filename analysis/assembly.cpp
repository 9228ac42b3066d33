#include "analysis/assembly.hpp"

#include "analysis/element_kernel.hpp"
#include "analysis/phase_times.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <limits>
#include <omp.h>

namespace mortise {

namespace {

/// A body's node graph: the elements of each node, and its sorted neighbours (itself included;
/// a node of no element keeps only itself, a diagonal entry).
struct NodeGraph {
  std::vector<int> first_element, element_of; ///< the elements of node a
  std::vector<int> first_neighbour, neighbours;
};

/// Nodes in parallel, each thread with its own marks; the result does not depend on the thread
/// count.
NodeGraph node_graph(const Body& body) {
  const std::vector<ElementGeometry>& elements = body.mesh.elements;
  const int n_nodes = body.mesh.n_nodes();
  const int n_elements = static_cast<int>(elements.size());
  NodeGraph g;
  g.first_element.assign(n_nodes + 1, 0);
  for (const ElementGeometry& e : elements)
    for (const int a : e.nodes)
      ++g.first_element[a + 1];
  for (int a = 0; a < n_nodes; ++a)
    g.first_element[a + 1] += g.first_element[a];
  g.element_of.resize(g.first_element[n_nodes]);
  {
    std::vector<int> next(g.first_element.begin(), g.first_element.end() - 1);
    for (int e = 0; e < n_elements; ++e)
      for (const int a : elements[e].nodes)
        g.element_of[next[a]++] = e;
  }
  std::vector<std::vector<int>> adjacent(n_nodes);
  int too_many = -1; // the first node with more than 65535 neighbours
#pragma omp parallel
  {
    std::vector<int> stamp(n_nodes, -1);
#pragma omp for schedule(static)
    for (int a = 0; a < n_nodes; ++a) {
      std::vector<int>& list = adjacent[a];
      stamp[a] = a;
      list.push_back(a);
      for (int k = g.first_element[a]; k < g.first_element[a + 1]; ++k)
        for (const int c : elements[g.element_of[k]].nodes)
          if (stamp[c] != a) {
            stamp[c] = a;
            list.push_back(c);
          }
      std::sort(list.begin(), list.end());
      if (list.size() > 65535) {
#pragma omp critical
        too_many = too_many < 0 ? a : std::min(too_many, a);
      }
    }
  }
  MORTISE_CHECK(too_many < 0, "body \"" << body.name << "\": node " << too_many << " couples with "
                                        << adjacent[too_many].size() << " nodes (at most 65535)");
  g.first_neighbour.assign(n_nodes + 1, 0);
  for (int a = 0; a < n_nodes; ++a)
    g.first_neighbour[a + 1] = g.first_neighbour[a] + static_cast<int>(adjacent[a].size());
  g.neighbours.resize(g.first_neighbour[n_nodes]);
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes; ++a)
    std::copy(adjacent[a].begin(), adjacent[a].end(), g.neighbours.begin() + g.first_neighbour[a]);
  return g;
}

/// The tangent's pattern: column (a, j) of a body holds the dofs of a's neighbours, 3 entries per
/// neighbour, sorted; the values zero.
void tangent_pattern(const std::vector<Body>& bodies, const DofMap& dofs,
                     const std::vector<NodeGraph>& graphs, SparseMatrix& tangent) {
  std::vector<int> outer(dofs.n_dofs + 1, 0);
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b)
    for (int a = 0; a < bodies[b].mesh.n_nodes(); ++a)
      for (int j = 0; j < 3; ++j)
        outer[dofs.dof(b, a, j) + 1] =
            3 * (graphs[b].first_neighbour[a + 1] - graphs[b].first_neighbour[a]);
  for (int d = 0; d < dofs.n_dofs; ++d)
    outer[d + 1] += outer[d];
  tangent.resize(dofs.n_dofs, dofs.n_dofs);
  tangent.resizeNonZeros(static_cast<Eigen::Index>(outer[dofs.n_dofs]));
  std::copy(outer.begin(), outer.end(), tangent.outerIndexPtr());
  int* inner = tangent.innerIndexPtr();
  double* values = tangent.valuePtr();
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const NodeGraph& g = graphs[b];
    const int n_nodes = bodies[b].mesh.n_nodes();
#pragma omp parallel for schedule(static)
    for (int a = 0; a < n_nodes; ++a)
      for (int j = 0; j < 3; ++j) {
        int at = outer[dofs.dof(b, a, j)];
        for (int k = g.first_neighbour[a]; k < g.first_neighbour[a + 1]; ++k)
          for (int i = 0; i < 3; ++i, ++at) {
            inner[at] = dofs.dof(b, g.neighbours[k], i);
            values[at] = 0.0;
          }
      }
  }
}

/// The ranks of every element's node pairs (BodyPattern::ranks), through a dense map of node b's
/// neighbours (each node writes the entries of its own column blocks: disjoint).
void element_ranks(const std::vector<ElementGeometry>& elements, const NodeGraph& g,
                   std::vector<std::size_t>& first_rank, std::vector<std::uint16_t>& ranks) {
  const int n_nodes = static_cast<int>(g.first_element.size()) - 1;
  const int n_elements = static_cast<int>(elements.size());
  first_rank.assign(n_elements + 1, 0);
  for (int e = 0; e < n_elements; ++e)
    first_rank[e + 1] = first_rank[e] + elements[e].nodes.size() * elements[e].nodes.size();
  ranks.resize(first_rank[n_elements]);
#pragma omp parallel
  {
    std::vector<int> rank(n_nodes, -1);
#pragma omp for schedule(static)
    for (int node = 0; node < n_nodes; ++node) {
      for (int k = g.first_neighbour[node]; k < g.first_neighbour[node + 1]; ++k)
        rank[g.neighbours[k]] = k - g.first_neighbour[node];
      for (int k = g.first_element[node]; k < g.first_element[node + 1]; ++k) {
        const int e = g.element_of[k];
        const std::vector<int>& nodes = elements[e].nodes;
        const std::size_t m = nodes.size();
        for (std::size_t b_local = 0; b_local < m; ++b_local)
          if (nodes[b_local] == node)
            for (std::size_t a = 0; a < m; ++a)
              ranks[first_rank[e] + b_local * m + a] = static_cast<std::uint16_t>(rank[nodes[a]]);
      }
    }
  }
}

/// Groups of consecutive elements (neighbours in a patch's numbering, so a group's scatter
/// reuses its columns in cache), coloured greedily: each group takes the smallest colour no
/// group sharing a node has. The size depends on the mesh only, not on the thread count.
std::vector<std::vector<SystemAssembler::ElementRange>>
coloured_groups(const std::vector<ElementGeometry>& elements, const NodeGraph& g) {
  const int n_elements = static_cast<int>(elements.size());
  std::vector<std::vector<SystemAssembler::ElementRange>> colours;
  const int size = std::clamp(n_elements / 256, 1, 32);
  const int n_groups = (n_elements + size - 1) / size;
  std::vector<int> colour(n_elements, -1), taken; // (each element has its group's)
  for (int group = 0; group < n_groups; ++group) {
    const int first = group * size, last = std::min(first + size, n_elements);
    for (int e = first; e < last; ++e)
      for (const int a : elements[e].nodes)
        for (int k = g.first_element[a]; k < g.first_element[a + 1]; ++k) {
          const int c = colour[g.element_of[k]];
          if (c >= 0) {
            if (c >= static_cast<int>(taken.size()))
              taken.resize(c + 1, -1);
            taken[c] = group;
          }
        }
    int c = 0;
    while (c < static_cast<int>(taken.size()) && taken[c] == group)
      ++c;
    std::fill(colour.begin() + first, colour.begin() + last, c);
    if (c >= static_cast<int>(colours.size()))
      colours.resize(c + 1);
    colours[c].push_back({first, last});
  }
  return colours;
}

} // namespace

SystemAssembler::SystemAssembler(const std::vector<Body>& bodies)
    : bodies_(bodies), dofs_(dof_map(bodies)), patterns_(bodies.size()) {
  const PhaseTimer timer(Phase::pattern);
  std::vector<NodeGraph> graphs;
  for (const Body& body : bodies)
    graphs.push_back(node_graph(body));
  tangent_pattern(bodies, dofs_, graphs, tangent_);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    element_ranks(bodies[b].mesh.elements, graphs[b], patterns_[b].first_rank, patterns_[b].ranks);
    patterns_[b].colours = coloured_groups(bodies[b].mesh.elements, graphs[b]);
  }
}

SystemAssembler::Result SystemAssembler::assemble(const Eigen::VectorXd& u, Eigen::VectorXd& R,
                                                  bool with_tangent) {
  const PhaseTimer timer(Phase::bulk_assembly);
  R.setZero(dofs_.n_dofs);
  if (with_tangent)
    std::fill(tangent_.valuePtr(), tangent_.valuePtr() + tangent_.nonZeros(), 0.0);
  Result result;
  struct Local {
    Eigen::VectorXd R;
    Eigen::MatrixXd K;
    Eigen::MatrixXd u_e;
  };
  std::vector<Local> scratch(omp_get_max_threads());
  const int* outer = tangent_.outerIndexPtr();
  double* values = tangent_.valuePtr();
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    const Body& body = bodies_[b];
    const BodyPattern& pattern = patterns_[b];
    int first_invalid = std::numeric_limits<int>::max();
    for (const std::vector<ElementRange>& groups : pattern.colours) {
      // No two groups of a colour share a node: their scatters touch disjoint entries.
#pragma omp parallel for schedule(dynamic, 1)
      for (std::size_t k = 0; k < groups.size(); ++k)
        for (int e = groups[k].first; e < groups[k].last; ++e) {
          const ElementGeometry& element = body.mesh.elements[e];
          const int m = static_cast<int>(element.nodes.size());
          Local& local = scratch[omp_get_thread_num()];
          local.u_e.resize(m, 3);
          for (int a = 0; a < m; ++a)
            for (int i = 0; i < 3; ++i)
              local.u_e(a, i) = u[dofs_.dof(b, element.nodes[a], i)];
          if (!element_residual_tangent(element, body.material_of(element.region), local.u_e,
                                        local.R, with_tangent ? &local.K : nullptr)) {
#pragma omp critical(mortise_first_invalid)
            first_invalid = std::min(first_invalid, e);
            continue;
          }
          for (int a = 0; a < m; ++a)
            for (int i = 0; i < 3; ++i)
              R[dofs_.dof(b, element.nodes[a], i)] += local.R[3 * a + i];
          if (!with_tangent)
            continue;
          const std::uint16_t* rank = pattern.ranks.data() + pattern.first_rank[e];
          for (int c = 0; c < m; ++c)
            for (int j = 0; j < 3; ++j) {
              double* column = values + outer[dofs_.dof(b, element.nodes[c], j)];
              for (int a = 0; a < m; ++a)
                for (int i = 0; i < 3; ++i)
                  column[3 * rank[c * m + a] + i] += local.K(3 * a + i, 3 * c + j);
            }
        }
    }
    if (first_invalid != std::numeric_limits<int>::max() && result.valid)
      result = {false, b, first_invalid};
  }
  return result;
}

void SystemAssembler::add_to_tangent(const std::vector<int>& d, const Eigen::MatrixXd& local) {
  for (std::size_t j = 0; j < d.size(); ++j) {
    const int c = d[j];
    const int* rows = tangent_.innerIndexPtr() + tangent_.outerIndexPtr()[c];
    const int n_rows = tangent_.outerIndexPtr()[c + 1] - tangent_.outerIndexPtr()[c];
    double* values = tangent_.valuePtr() + tangent_.outerIndexPtr()[c];
    for (std::size_t i = 0; i < d.size(); ++i) {
      const int position = static_cast<int>(std::lower_bound(rows, rows + n_rows, d[i]) - rows);
      MORTISE_ASSERT(position < n_rows && rows[position] == d[i]);
      values[position] += local(i, j);
    }
  }
}

void eliminate_dofs(SparseMatrix& K, const std::vector<char>& is_constrained) {
  for (int c = 0; c < K.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(K, c); it; ++it)
      if (is_constrained[it.row()] || is_constrained[c])
        it.valueRef() = it.row() == c ? 1.0 : 0.0;
}

} // namespace mortise
