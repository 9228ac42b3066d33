#pragma once
// What a later stage (contact) adds to the analysis system, through one small interface: extra
// unknowns appended after the displacement dofs (contact multipliers), and its share of the
// residual and of the tangent. The analysis knows nothing else about it.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <string>
#include <vector>

namespace mortise {

class SystemContribution {
public:
  virtual ~SystemContribution() = default;

  /// Number of unknowns of its own (0 for a penalty contact).
  virtual int n_unknowns() const = 0;

  struct Evaluation {
    int iteration = 0; ///< Newton iteration within the step (0: the step's first)
    double time = 0.0; ///< pseudo-time of the step's target
  };
  /// Adds the residual (to R, size: all unknowns) and, if K is given, the tangent entries at the
  /// state x (displacements, then every contribution's unknowns; its own start at `first`).
  /// Entries may couple any unknowns: the solver rebuilds the pattern when it changes.
  virtual void add(const Eigen::VectorXd& x, int first, const Evaluation& at, Eigen::VectorXd& R,
                   std::vector<Eigen::Triplet<double>>* K) = 0;

  /// The discrete part of the state of the last evaluation (the contact active set): Newton's
  /// line search lets an update through that changes it.
  virtual std::vector<char> discrete_state() const { return {}; }

  /// One line on the state of the last evaluation for the Newton printout (e.g. active points).
  virtual std::string status() const { return {}; }
};

} // namespace mortise
