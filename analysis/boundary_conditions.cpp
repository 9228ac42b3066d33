#include "analysis/boundary_conditions.hpp"

#include "geometry/error.hpp"

namespace mortise {

double TimeFunction::operator()(double t) const {
  if (points.empty())
    return 0.0;
  if (t <= points.front().first)
    return points.front().second;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (t <= points[k].first) {
      const auto [t0, f0] = points[k - 1];
      const auto [t1, f1] = points[k];
      return t1 > t0 ? f0 + (f1 - f0) * (t - t0) / (t1 - t0) : f1;
    }
  return points.back().second;
}

void prescribed_dofs(const std::vector<Body>& bodies, const DofMap& dofs, const LoadCase& loads,
                     double t, std::vector<char>& constrained, Eigen::VectorXd& values) {
  constrained.assign(dofs.n_dofs, 0);
  values.setZero(dofs.n_dofs);
  for (const DisplacementCondition& c : loads.displacements)
    for (const int node : c.nodes) {
      const int d = dofs.dof(c.body, node, c.component);
      constrained[d] = 1;
      values[d] = c.value * c.f(t);
    }
  for (const RigidMotionCondition& c : loads.rigid_motions) {
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(c.angle * c.f_rotation(t), c.axis.normalized()).toRotationMatrix();
    for (const int node : c.nodes) {
      const Eigen::Vector3d X = bodies[c.body].mesh.reference_nodes.row(node);
      const Eigen::Vector3d u =
          c.center + Q * (X - c.center) + c.f_translation(t) * c.translation - X;
      for (int i = 0; i < 3; ++i) {
        constrained[dofs.dof(c.body, node, i)] = 1;
        values[dofs.dof(c.body, node, i)] = u[i];
      }
    }
  }
}

Eigen::VectorXd external_forces(const std::vector<Body>& bodies, const DofMap& dofs,
                                const LoadCase& loads, double t) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs.n_dofs);
  for (const FaceLoad& load : loads.face_loads) {
    const BodyDiscretization& mesh = bodies[load.body].mesh;
    const auto faces = mesh.faces.find(load.face);
    MORTISE_CHECK(faces != mesh.faces.end(), "body \"" << bodies[load.body].name
                                                       << "\" has no boundary named \"" << load.face
                                                       << "\"");
    const double factor = load.f(t);
    for (const FaceGeometry& face : faces->second)
      for (int q = 0; q < face.n_quadrature_points(); ++q) {
        const Eigen::Vector3d area = face.normals.row(q).transpose(); // N dA w
        Eigen::Vector3d traction_dA = Eigen::Vector3d::Zero();
        switch (load.kind) {
        case FaceLoad::Kind::pressure:
          traction_dA = -load.magnitude * area;
          break;
        case FaceLoad::Kind::traction:
          traction_dA = load.vector * area.norm();
          break;
        case FaceLoad::Kind::projected:
          traction_dA = load.magnitude * std::abs(area.dot(load.vector)) * load.vector;
          break;
        }
        for (int a = 0; a < static_cast<int>(face.nodes.size()); ++a)
          for (int i = 0; i < 3; ++i)
            f[dofs.dof(load.body, face.nodes[a], i)] += factor * face.values(q, a) * traction_dA[i];
      }
  }
  for (const BodyForce& load : loads.body_forces) {
    const double factor = load.f(t);
    for (const ElementGeometry& element : bodies[load.body].mesh.elements)
      for (int q = 0; q < element.n_quadrature_points(); ++q)
        for (int a = 0; a < static_cast<int>(element.nodes.size()); ++a)
          for (int i = 0; i < 3; ++i)
            f[dofs.dof(load.body, element.nodes[a], i)] +=
                factor * element.values(q, a) * element.weights[q] * load.force[i];
  }
  return f;
}

} // namespace mortise
