#include "analysis/assembly.hpp"

#include "analysis/element_kernel.hpp"
#include "analysis/phase_times.hpp"
#include "geometry/error.hpp"

#include <algorithm>

namespace mortise {

DofMap::DofMap(const std::vector<Body>& bodies) {
  for (const Body& b : bodies) {
    offset.push_back(n_dofs);
    n_dofs += 3 * b.mesh.n_nodes();
  }
}

namespace {

std::vector<int> element_dofs(const DofMap& dofs, int body, const ElementGeometry& element) {
  std::vector<int> result;
  result.reserve(3 * element.nodes.size());
  for (const int node : element.nodes)
    for (int i = 0; i < 3; ++i)
      result.push_back(dofs.dof(body, node, i));
  return result;
}

} // namespace

SystemAssembler::SystemAssembler(const std::vector<Body>& bodies) : bodies_(bodies), dofs_(bodies) {
  const PhaseTimer timer(Phase::pattern);
  // Pattern: every pair of dofs of one element, column by column.
  std::vector<std::vector<int>> columns(dofs_.n_dofs);
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b)
    for (const ElementGeometry& element : bodies[b].mesh.elements) {
      const std::vector<int> d = element_dofs(dofs_, b, element);
      for (const int c : d)
        columns[c].insert(columns[c].end(), d.begin(), d.end());
    }
  std::vector<Eigen::Triplet<double>> entries;
  for (int c = 0; c < dofs_.n_dofs; ++c) {
    std::sort(columns[c].begin(), columns[c].end());
    columns[c].erase(std::unique(columns[c].begin(), columns[c].end()), columns[c].end());
    if (columns[c].empty()) // a node of no element keeps a diagonal entry
      columns[c].push_back(c);
    for (const int r : columns[c])
      entries.emplace_back(r, c, 0.0);
    std::vector<int>().swap(columns[c]);
  }
  tangent_.resize(dofs_.n_dofs, dofs_.n_dofs);
  tangent_.setFromTriplets(entries.begin(), entries.end());
  tangent_.makeCompressed();
}

SystemAssembler::Result SystemAssembler::assemble(const Eigen::VectorXd& u, Eigen::VectorXd& R,
                                                  bool with_tangent) {
  const PhaseTimer timer(Phase::bulk_assembly);
  R.setZero(dofs_.n_dofs);
  if (with_tangent)
    std::fill(tangent_.valuePtr(), tangent_.valuePtr() + tangent_.nonZeros(), 0.0);
  Result result;
  constexpr int block = 64;
  struct Local {
    Eigen::VectorXd R;
    Eigen::MatrixXd K;
    bool valid = true;
  };
  std::vector<Local> locals(block);
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    const Body& body = bodies_[b];
    const int n_elements = static_cast<int>(body.mesh.elements.size());
    for (int first = 0; first < n_elements; first += block) {
      const int count = std::min(block, n_elements - first);
#pragma omp parallel for schedule(dynamic)
      for (int k = 0; k < count; ++k) {
        const ElementGeometry& element = body.mesh.elements[first + k];
        const int n = static_cast<int>(element.nodes.size());
        Eigen::MatrixXd u_e(n, 3);
        for (int a = 0; a < n; ++a)
          for (int i = 0; i < 3; ++i)
            u_e(a, i) = u[dofs_.dof(b, element.nodes[a], i)];
        Local& local = locals[k];
        const Material& material = body.material_of(element.region);
        local.valid = element_residual_tangent(element, material, u_e, local.R,
                                               with_tangent ? &local.K : nullptr);
      }
      // Scatter in element order: the same sums whatever the number of threads.
      for (int k = 0; k < count; ++k) {
        const Local& local = locals[k];
        if (!local.valid && result.valid) {
          result = {false, b, first + k};
        }
        if (!local.valid)
          continue;
        const std::vector<int> d = element_dofs(dofs_, b, body.mesh.elements[first + k]);
        for (std::size_t i = 0; i < d.size(); ++i)
          R[d[i]] += local.R[i];
        if (with_tangent)
          add_to_tangent(d, local.K);
      }
    }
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
