#include "contact/contact_search.hpp"

#include "core/error.hpp"
#include "geometry/bezier_extraction.hpp"

#include <algorithm>
#include <numeric>

namespace mortise {

MasterFacets master_facets(const NurbsPatch& surface, double margin) {
  MORTISE_CHECK(surface.parametric_dimension() == 2,
                "a master surface has 2 parametric directions, this patch has "
                    << surface.parametric_dimension());
  MasterFacets facets;
  facets.extraction = bezier_extraction(surface);
  const BezierExtraction& extraction = facets.extraction;
  update_facet_boxes(facets, surface, margin);
  for (int e = 0; e < extraction.n_elements(); ++e) {
    const std::array<int, 3> index = extraction.element_index(e);
    const std::vector<double>& bu = extraction.directions[0].breakpoints;
    const std::vector<double>& bv = extraction.directions[1].breakpoints;
    facets.parameter_boxes.push_back(
        {bu[index[0]], bu[index[0] + 1], bv[index[1]], bv[index[1] + 1]});
  }
  return facets;
}

void update_facet_boxes(MasterFacets& facets, const NurbsPatch& surface, double margin) {
  const BezierExtraction& extraction = facets.extraction;
  const HomogeneousNet pw = surface.homogeneous();
  facets.boxes.resize(extraction.n_elements());
  for (int e = 0; e < extraction.n_elements(); ++e) {
    const HomogeneousNet q = element_bezier_points(surface, pw, extraction, e);
    AxisAlignedBox box;
    for (int a = 0; a < q.rows(); ++a)
      box.extend(Eigen::Vector3d(q.row(a).head<3>().transpose() / q(a, 3)));
    box.lo.array() -= margin;
    box.hi.array() += margin;
    facets.boxes[e] = box;
  }
}

BoundingVolumeHierarchy::BoundingVolumeHierarchy(std::vector<AxisAlignedBox> boxes)
    : boxes_(std::move(boxes)), order_(boxes_.size()) {
  std::iota(order_.begin(), order_.end(), 0);
  if (!boxes_.empty())
    build(0, static_cast<int>(boxes_.size()));
}

void BoundingVolumeHierarchy::refit(std::vector<AxisAlignedBox> boxes) {
  MORTISE_ASSERT(boxes.size() == boxes_.size());
  boxes_ = std::move(boxes);
  // build() numbers a node before its children: in reverse order every child comes first.
  for (auto node = nodes_.rbegin(); node != nodes_.rend(); ++node) {
    node->box = AxisAlignedBox{};
    if (node->left < 0) {
      for (int k = node->first; k < node->first + node->count; ++k)
        node->box.extend(boxes_[order_[k]]);
    } else {
      node->box.extend(nodes_[node->left].box);
      node->box.extend(nodes_[node->right].box);
    }
  }
}

int BoundingVolumeHierarchy::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  AxisAlignedBox box;
  for (int k = first; k < first + count; ++k)
    box.extend(boxes_[order_[k]]);
  nodes_[index].box = box;
  if (count <= 4) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // split at the median of the box centres along the longest axis
  int axis = 0;
  (box.hi - box.lo).maxCoeff(&axis);
  const auto begin = order_.begin() + first;
  std::nth_element(begin, begin + count / 2, begin + count, [&](int a, int b) {
    return boxes_[a].lo[axis] + boxes_[a].hi[axis] < boxes_[b].lo[axis] + boxes_[b].hi[axis];
  });
  const int left = build(first, count / 2);
  const int right = build(first + count / 2, count - count / 2);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

std::vector<int> BoundingVolumeHierarchy::candidates(const AxisAlignedBox& query) const {
  std::vector<int> found;
  if (nodes_.empty())
    return found;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (!node.box.meets(query))
      continue;
    if (node.left < 0) {
      for (int k = node.first; k < node.first + node.count; ++k)
        if (boxes_[order_[k]].meets(query))
          found.push_back(order_[k]);
    } else {
      stack.push_back(node.left);
      stack.push_back(node.right);
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<int> BoundingVolumeHierarchy::candidates(const Eigen::Vector3d& x) const {
  AxisAlignedBox point;
  point.lo = point.hi = x;
  return candidates(point);
}

} // namespace mortise
