#include "analysis/rigid_modes.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

namespace mortise {

namespace {

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

/// "x", "y" or "z" where v lies along an axis, else its components.
std::string direction_text(const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(v[i]) >= (1 - 1e-9) * v.norm())
      return std::string(1, static_cast<char>('x' + i));
  return vector_text(v.normalized());
}

} // namespace

std::string RigidMotion::describe() const {
  if (rotation.norm() <= 1e-9 * translation.norm())
    return "translation along " + direction_text(translation);
  return "rotation about " + direction_text(rotation) + " through " + vector_text(axis_point);
}

std::vector<RigidMotion> free_rigid_motions(const std::vector<Body>& bodies, int body,
                                            const DofMap& dofs,
                                            const std::vector<char>& constrained) {
  const Eigen::MatrixXd& X = bodies[body].mesh.reference_nodes;
  if (X.rows() == 0)
    return {};
  const Eigen::Vector3d c = X.colwise().mean().transpose();
  const Eigen::Vector3d low = X.colwise().minCoeff().transpose();
  const Eigen::Vector3d high = X.colwise().maxCoeff().transpose();
  const double size = (high - low).norm() > 0 ? (high - low).norm() : 1.0;
  // C^T C over the prescribed dofs, C's columns the unit motions e_k and e_k x (X - c) / size,
  // so that its six columns are of one scale.
  Eigen::Matrix<double, 6, 6> CtC = Eigen::Matrix<double, 6, 6>::Zero();
  int rows = 0;
  for (int a = 0; a < X.rows(); ++a) {
    const Eigen::Vector3d arm = (X.row(a).transpose() - c) / size;
    for (int i = 0; i < 3; ++i) {
      if (!constrained[dofs.dof(body, a, i)])
        continue;
      Eigen::Matrix<double, 6, 1> row = Eigen::Matrix<double, 6, 1>::Zero();
      row[i] = 1.0;
      for (int k = 0; k < 3; ++k)
        row[3 + k] = Eigen::Vector3d::Unit(k).cross(arm)[i];
      CtC += row * row.transpose();
      ++rows;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(CtC);
  // A motion the prescribed dofs restrain has |C q|^2 >= O(1) (some dof sees O(1) of it);
  // round-off leaves the free ones at O(1e-16) of the number of rows.
  const double threshold = 1e-10 * std::max(1, rows);
  std::vector<RigidMotion> free;
  for (int k = 0; k < 6; ++k) {
    if (eigen.eigenvalues()[k] > threshold)
      continue;
    Eigen::Matrix<double, 6, 1> q = eigen.eigenvectors().col(k);
    for (int i = 0; i < 6; ++i) // (round-off of the eigenvectors)
      if (std::abs(q[i]) < 1e-10)
        q[i] = 0.0;
    int largest = 0;
    q.cwiseAbs().maxCoeff(&largest);
    if (q[largest] < 0)
      q = -q;
    RigidMotion motion;
    motion.translation = q.head<3>();
    motion.rotation = q.tail<3>() / size;
    // u = t + w x (X - c): the axis passes through c + w x t / |w|^2
    if (motion.rotation.squaredNorm() > 0)
      motion.axis_point =
          c + motion.rotation.cross(motion.translation) / motion.rotation.squaredNorm();
    free.push_back(motion);
  }
  return free;
}

} // namespace mortise
