#include "analysis/boundary_conditions.hpp"

#include "core/error.hpp"

#include <algorithm>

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

namespace {

Eigen::Vector3d rigid_displacement(const RigidMotionCondition& c, const Eigen::Matrix3d& Q,
                                   const Eigen::Vector3d& X, double t) {
  return c.center + Q * (X - c.center) + c.f_translation(t) * c.translation - X;
}

Eigen::Matrix3d rotation(const RigidMotionCondition& c, double t) {
  return Eigen::AngleAxisd(c.angle * c.f_rotation(t), c.axis.normalized()).toRotationMatrix();
}

} // namespace

void prescribed_dofs(const std::vector<Body>& bodies, const DofMap& dofs, const LoadCase& loads,
                     double t, std::vector<char>& constrained, Eigen::VectorXd& values) {
  constrained.assign(dofs.n_dofs, 0);
  values.setZero(dofs.n_dofs);
  for (const DisplacementCondition& c : loads.displacements)
    for (const int node : c.nodes) {
      const int d = dofs.dof(c.body, node, c.component);
      constrained[d] = 1;
      if (!c.hold)
        values[d] += c.value * c.f(t);
    }
  for (const RigidMotionCondition& c : loads.rigid_motions) {
    const Eigen::Matrix3d Q = rotation(c, t);
    for (const int node : c.nodes) {
      const Eigen::Vector3d u =
          rigid_displacement(c, Q, bodies[c.body].mesh.reference_nodes.row(node).transpose(), t);
      for (int i = 0; i < 3; ++i) {
        constrained[dofs.dof(c.body, node, i)] = 1;
        values[dofs.dof(c.body, node, i)] += u[i];
      }
    }
  }
}

void check_conditions(const std::vector<Body>& bodies, const LoadCase& loads) {
  const DofMap dofs = dof_map(bodies);
  std::vector<const std::string*> held(dofs.n_dofs, nullptr); // the first hold of every dof
  for (const DisplacementCondition& c : loads.displacements)
    if (c.hold)
      for (const int node : c.nodes) {
        const std::string*& h = held[dofs.dof(c.body, node, c.component)];
        if (!h)
          h = &c.label;
      }
  auto check = [&](int d, const std::string& motion) {
    if (held[d])
      throw Error(*held[d] + " holds the " + std::string(1, "xyz"[d % 3]) +
                  " component of nodes that " + motion +
                  " moves: the two conflict (drop the hold, or that component of the motion)");
  };
  for (const DisplacementCondition& c : loads.displacements)
    if (!c.hold)
      for (const int node : c.nodes)
        check(dofs.dof(c.body, node, c.component), c.label);
  for (const RigidMotionCondition& c : loads.rigid_motions)
    for (const int node : c.nodes)
      for (int i = 0; i < 3; ++i)
        check(dofs.dof(c.body, node, i), c.label);
}

Reaction reaction(const ReactionGroup& group, const std::vector<Body>& bodies, const DofMap& dofs,
                  const Eigen::VectorXd& out_of_balance, const Eigen::VectorXd& u) {
  Reaction result;
  const Body& body = bodies[group.body];
  Eigen::Vector3d center = group.moment_center.value_or(Eigen::Vector3d::Zero());
  if (group.moment_center) {
    result.moment = Eigen::Vector3d::Zero();
    if (group.moment_center_follows) {
      std::vector<int> nodes;
      for (const int d : group.dofs)
        nodes.push_back((d - dofs.offset[group.body]) / 3);
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const int node : nodes)
        for (int j = 0; j < 3; ++j)
          mean[j] += u[dofs.dof(group.body, node, j)];
      if (!nodes.empty())
        center += mean / static_cast<double>(nodes.size());
    }
  }
  for (const int d : group.dofs) {
    const int local = d - dofs.offset[group.body];
    const int node = local / 3, i = local % 3;
    result.force[i] += out_of_balance[d];
    result.constrained[i] = true;
    if (result.moment) {
      Eigen::Vector3d x = body.mesh.reference_nodes.row(node).transpose();
      for (int j = 0; j < 3; ++j)
        x[j] += u[dofs.dof(group.body, node, j)];
      Eigen::Vector3d R = Eigen::Vector3d::Zero();
      R[i] = out_of_balance[d];
      *result.moment += (x - center).cross(R);
    }
  }
  return result;
}

std::vector<ReactionGroup> face_reaction_groups(const std::vector<Body>& bodies,
                                                const LoadCase& loads) {
  const DofMap dofs = dof_map(bodies);
  std::vector<char> counted(dofs.n_dofs, 0);
  std::vector<ReactionGroup> groups;
  auto group_of = [&](int body, const std::string& face) -> ReactionGroup& {
    const std::string name = bodies[body].name + "/" + (face.empty() ? "all" : face);
    for (ReactionGroup& g : groups)
      if (g.name == name)
        return g;
    groups.push_back({name, body, {}, std::nullopt, false, std::nullopt});
    return groups.back();
  };
  auto claim = [&](ReactionGroup& g, int d) {
    if (!counted[d]) {
      counted[d] = 1;
      g.dofs.push_back(d);
    }
  };
  // (in the order of the conditions: displacements, then rigid motions, as the scene lists them)
  for (const DisplacementCondition& c : loads.displacements) {
    ReactionGroup& g = group_of(c.body, c.face);
    for (const int node : c.nodes)
      claim(g, dofs.dof(c.body, node, c.component));
  }
  for (const RigidMotionCondition& c : loads.rigid_motions) {
    ReactionGroup& g = group_of(c.body, c.face);
    for (const int node : c.nodes)
      for (int i = 0; i < 3; ++i)
        claim(g, dofs.dof(c.body, node, i));
  }
  for (ReactionGroup& g : groups)
    std::sort(g.dofs.begin(), g.dofs.end());
  return groups;
}

Eigen::VectorXd external_forces(const std::vector<Body>& bodies, const DofMap& dofs,
                                const LoadCase& loads, double t) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs.n_dofs);
  for (const FaceLoad& load : loads.face_loads) {
    if (load.follower)
      continue;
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

namespace mortise {

bool has_follower_loads(const LoadCase& loads) {
  for (const FaceLoad& load : loads.face_loads)
    if (load.follower)
      return true;
  return false;
}

namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

} // namespace

void add_follower_loads(const std::vector<Body>& bodies, const DofMap& dofs, const LoadCase& loads,
                        double t, const Eigen::VectorXd& u, Eigen::VectorXd& f,
                        SystemAssembler* tangent) {
  for (const FaceLoad& load : loads.face_loads) {
    if (!load.follower)
      continue;
    const double p = load.magnitude * load.f(t);
    const BodyDiscretization& mesh = bodies[load.body].mesh;
    for (const FaceGeometry& face : mesh.faces.at(load.face)) {
      const int n = static_cast<int>(face.nodes.size());
      Eigen::MatrixXd x(n, 3);
      std::vector<int> d(3 * n);
      for (int a = 0; a < n; ++a) {
        x.row(a) = mesh.reference_nodes.row(face.nodes[a]);
        for (int i = 0; i < 3; ++i) {
          d[3 * a + i] = dofs.dof(load.body, face.nodes[a], i);
          x(a, i) += u[d[3 * a + i]];
        }
      }
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
      for (int q = 0; q < face.n_quadrature_points(); ++q) {
        const Eigen::MatrixXd& dR = face.derivatives[q];
        const Eigen::Vector3d xs = x.transpose() * dR.col(0);
        const Eigen::Vector3d xt = x.transpose() * dR.col(1);
        const Eigen::Vector3d area = xs.cross(xt); // n da / (ds dt)
        const double w = face.gauss_weights[q];
        for (int a = 0; a < n; ++a) {
          const double Ra = face.values(q, a);
          for (int i = 0; i < 3; ++i)
            f[d[3 * a + i]] -= p * Ra * area[i] * w;
          if (!tangent)
            continue;
          // d(x_s x x_t) = (R_b,t [x_s]x - R_b,s [x_t]x) du_b; -df/du = +p int R_a (...)
          for (int b = 0; b < n; ++b)
            K.block<3, 3>(3 * a, 3 * b) +=
                p * Ra * w * (dR(b, 1) * cross_matrix(xs) - dR(b, 0) * cross_matrix(xt));
        }
      }
      if (tangent)
        tangent->add_to_tangent(d, K);
    }
  }
}

} // namespace mortise
