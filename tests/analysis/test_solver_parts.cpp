// The parts of the nonlinear solve on algebraic problems, without a finite element: Newton on a
// scalar equation (quadratic convergence), the line search on an arctangent that plain Newton
// overshoots, the load stepper's cutback and growth, continuation and relaxation past the fold of
// a two-dof snap-through, and the semi-smooth Newton of a one-constraint complementarity problem
// (a spring against an obstacle, augmented Lagrangian).
#include "analysis/arc_length_continuation.hpp"
#include "analysis/line_search.hpp"
#include "analysis/load_stepper.hpp"
#include "analysis/newton_solver.hpp"
#include "analysis/relaxation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>

using namespace mortise;

namespace {

/// r(x, t) given by functions, with its Jacobian; the unknowns in `prescribed_` follow g(t).
class AlgebraicProblem final : public NonlinearProblem {
public:
  using Residual = std::function<Eigen::VectorXd(const Eigen::VectorXd&, double)>;
  using Jacobian = std::function<Eigen::MatrixXd(const Eigen::VectorXd&, double)>;
  AlgebraicProblem(int n, Residual residual, Jacobian jacobian,
                   LinearSolverKind solver = LinearSolverKind::lu, int n_primary = -1)
      : n_(n), n_primary_(n_primary < 0 ? n : n_primary), residual_(std::move(residual)),
        jacobian_(std::move(jacobian)), solver_(make_linear_solver(solver)) {}

  /// Unknown k prescribed to g(t).
  void prescribe(int k, std::function<double(double)> g) { prescribed_.emplace_back(k, g); }
  /// Makes the residual not a number where `broken(x, t)` (a model of an inverted element).
  std::function<bool(const Eigen::VectorXd&, double)> broken;
  /// The discrete state of an evaluation (a model of a contact active set).
  std::function<DiscreteState(const Eigen::VectorXd&)> state_of;

  int n_unknowns() const override { return n_; }
  int n_primary() const override { return n_primary_; }
  double size() const override { return 1.0; }
  PrescribedMotion prescribed(double t) const override {
    PrescribedMotion motion{std::vector<char>(n_, 0), Eigen::VectorXd::Zero(n_)};
    for (const auto& [k, g] : prescribed_) {
      motion.flags[k] = 1;
      motion.values[k] = g(t);
    }
    return motion;
  }
  Eigen::VectorXd external_loads(double) const override { return Eigen::VectorXd::Zero(n_); }
  ResidualEvaluation evaluate(const Eigen::VectorXd& x, double t, const PrescribedMotion& motion,
                              Eigen::VectorXd& r) override {
    ResidualEvaluation at;
    r = residual_(x, t);
    if (broken && broken(x, t))
      r.setConstant(std::numeric_limits<double>::quiet_NaN());
    out_of_balance_ = r;
    for (int k = 0; k < n_; ++k)
      if (motion.flags[k])
        r[k] = 0.0;
    at.norm = r.allFinite() ? r.norm() : std::numeric_limits<double>::quiet_NaN();
    at.scale = 1.0;
    if (state_of)
      at.state = state_of(x);
    // (every entry in the pattern, so that it does not change: the solver analyzes it once)
    const Eigen::MatrixXd J = jacobian_(x, t);
    std::vector<Eigen::Triplet<double>> entries;
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i)
        entries.emplace_back(i, j, J(i, j));
    K_.resize(n_, n_);
    K_.setFromTriplets(entries.begin(), entries.end());
    return at;
  }
  SparseMatrix& tangent() override { return K_; }
  const Eigen::VectorXd& out_of_balance() const override { return out_of_balance_; }
  LinearSolver& linear_solver() override { return *solver_; }

private:
  int n_, n_primary_;
  Residual residual_;
  Jacobian jacobian_;
  std::unique_ptr<LinearSolver> solver_;
  std::vector<std::pair<int, std::function<double(double)>>> prescribed_;
  SparseMatrix K_;
  Eigen::VectorXd out_of_balance_;
};

Eigen::VectorXd vector(std::initializer_list<double> values) {
  Eigen::VectorXd v(values.size());
  int k = 0;
  for (const double value : values)
    v[k++] = value;
  return v;
}

PathState start_at(const Eigen::VectorXd& x) {
  PathState path;
  path.x = x;
  path.out_of_balance = Eigen::VectorXd::Zero(x.size());
  return path;
}

/// The snap-through of a spring of energy c H(y) between the free unknown y and a prescribed
/// one p = 2 t (problem 0: y; 1: p): r_y = c (s^3 - 3 w^2 s + 2 w^3) - a p - q, s = y - 2w,
/// r_p = -a y. Its path y(p) is an S: stable for s < -w and s > w; under a growing p the lower
/// branch ends at a fold (s = -w: a p + q = 4 c w^3), beyond which the stable state is on the
/// upper branch.
struct SnapThrough {
  double c = 1.0, w = 0.5, a = 1.0, q = 0.0;
  /// The spring's force c (s^3 - 3 w^2 s + 2 w^3), s = y - 2w: a p + q at equilibrium.
  double force(double y) const {
    const double s = y - 2 * w;
    return c * (s * s * s - 3 * w * w * s + 2 * w * w * w);
  }
  AlgebraicProblem problem(LinearSolverKind solver) const {
    AlgebraicProblem p(
        2,
        [this](const Eigen::VectorXd& x, double) {
          return vector({force(x[0]) - a * x[1] - q, -a * x[0]});
        },
        [this](const Eigen::VectorXd& x, double) {
          const double s = x[0] - 2 * w;
          Eigen::MatrixXd J(2, 2);
          J << c * (3 * s * s - 3 * w * w), -a, -a, 0.0;
          return J;
        },
        solver);
    p.prescribe(1, [](double t) { return 2 * t; });
    return p;
  }
  double fold_load() const { return 4 * c * w * w * w; } ///< a p + q at the fold
};

} // namespace

TEST(NewtonSolver, ConvergesQuadraticallyOnAScalarEquation) {
  // r(x) = x^3 - 8 t from x = 1 at t = 1: the root 2, each residual at most a constant times the
  // square of the last (the constant |r''| / (2 r'^2) near the root is 6 x 2 / (2 x 144)).
  AlgebraicProblem problem(
      1, [](const Eigen::VectorXd& x, double t) { return vector({x[0] * x[0] * x[0] - 8 * t}); },
      [](const Eigen::VectorXd& x, double) {
        return Eigen::MatrixXd::Constant(1, 1, 3 * x[0] * x[0]);
      });
  PathState path = start_at(vector({1.0}));
  NewtonSettings settings;
  std::ostringstream log;
  const StepRecord step = NewtonSolver(settings).solve(problem, path, 1.0, {log});
  ASSERT_TRUE(step.converged) << log.str();
  // |r| <= 1e-10 |r_0| (residual_tolerance, r_0 = 7): |x - 2| <= 7e-10 / r'(2) = 5.8e-11
  EXPECT_NEAR(path.x[0], 2.0, 6e-11);
  EXPECT_EQ(path.t, 1.0);
  const std::vector<IterationRecord>& it = step.iterations;
  ASSERT_GE(it.size(), 4u);
  for (std::size_t k = 2; k + 1 < it.size(); ++k)
    EXPECT_LE(it[k].residual, 0.1 * it[k - 1].residual * it[k - 1].residual) << log.str();
}

TEST(NewtonSolver, AFailedSolveLeavesThePathAsItWas) {
  AlgebraicProblem problem(
      1, [](const Eigen::VectorXd& x, double t) { return vector({x[0] - t}); },
      [](const Eigen::VectorXd&, double) { return Eigen::MatrixXd::Identity(1, 1); });
  problem.broken = [](const Eigen::VectorXd& x, double) { return x[0] > 0.5; };
  PathState path = start_at(vector({0.0}));
  NewtonSettings settings;
  std::ostringstream log;
  const StepRecord step = NewtonSolver(settings).solve(problem, path, 1.0, {log});
  EXPECT_FALSE(step.converged);
  EXPECT_EQ(step.failure, "the residual is not a number");
  EXPECT_EQ(path.x[0], 0.0);
  EXPECT_EQ(path.t, 0.0);
}

TEST(LineSearch, TakesNewtonToTheRootOfAnArctangentThatPlainNewtonOvershoots) {
  // r(x) = atan(x) from x = 3: every full Newton update overshoots farther (|x| grows), the
  // backtracking one converges to 0.
  for (const int line_search : {0, 4}) {
    AlgebraicProblem problem(
        1, [](const Eigen::VectorXd& x, double) { return vector({std::atan(x[0])}); },
        [](const Eigen::VectorXd& x, double) {
          return Eigen::MatrixXd::Constant(1, 1, 1.0 / (1.0 + x[0] * x[0]));
        });
    PathState path = start_at(vector({3.0}));
    NewtonSettings settings;
    settings.max_line_search = line_search;
    std::ostringstream log;
    const StepRecord step = NewtonSolver(settings).solve(problem, path, 1.0, {log});
    if (line_search == 0) {
      EXPECT_FALSE(step.converged) << log.str();
      continue;
    }
    ASSERT_TRUE(step.converged) << log.str();
    EXPECT_NEAR(path.x[0], 0.0, 1e-12);
    EXPECT_LT(step.iterations[1].step_length, 1.0);
  }
}

TEST(LineSearch, ArmijoAQuadraticModelBetweenATenthAndAHalfAndFreePassesForNewStates) {
  NewtonSettings settings; // sufficient_decrease 0.1, branch_growth 1
  LineSearch search(settings, true);
  search.begin_solve(2.0);
  search.begin_update(1.0, DiscreteState{{0}, {}});
  ResidualEvaluation trial;
  trial.state = DiscreteState{{0}, {}};
  trial.norm = 0.89; // |r_s|^2 = 0.79 <= (1 - 0.2) |r_0|^2
  EXPECT_TRUE(search.passes(trial));
  trial.norm = 0.9; // 0.81 > 0.8
  EXPECT_FALSE(search.passes(trial));
  // The quadratic through |r_0|^2 = 1 (slope -2) and |r_1|^2 = 0.81: minimum at 1 / 1.81, over
  // the bound 0.5: halved.
  EXPECT_DOUBLE_EQ(search.backtrack(trial), 0.5);
  trial.norm = 3.0; // |r_0.5|^2 = 9: the minimum at 0.25 / 9 = 0.028, below 0.1 s: 0.05
  EXPECT_DOUBLE_EQ(search.backtrack(trial), 0.05);
  // A state not seen before passes up to branch_growth max(|r_0|, |r_first|) = 2.
  ResidualEvaluation other;
  other.state = DiscreteState{{1}, {}};
  other.norm = 1.9;
  EXPECT_TRUE(search.passes(other));
  other.norm = 2.1;
  EXPECT_FALSE(search.passes(other));
  // Once seen (an update started from it), it must decrease |r| like any other.
  search.begin_update(1.0, DiscreteState{{1}, {}});
  search.begin_update(1.0, DiscreteState{{0}, {}});
  other.norm = 1.5;
  EXPECT_FALSE(search.passes(other));
  // A trial whose branches changed halves the step whatever the model says.
  ResidualEvaluation jumped;
  jumped.state = DiscreteState{{0}, {7}};
  jumped.norm = 1.0;
  EXPECT_DOUBLE_EQ(search.backtrack(jumped), 0.5);
}

TEST(LoadStepper, CutsBackAStepThatFailsAndGrowsTheIncrementAgain) {
  // r(x) = x - t, not a number where an increment exceeds 0.3: one step to t = 1 is cut back
  // twice to 0.25, each easy increment doubles the next (0.5, which is cut back once): four
  // increments of 0.25 and four cutbacks.
  AlgebraicProblem problem(
      1, [](const Eigen::VectorXd& x, double t) { return vector({x[0] - t}); },
      [](const Eigen::VectorXd&, double) { return Eigen::MatrixXd::Identity(1, 1); });
  PathState path = start_at(vector({0.0}));
  problem.broken = [&path](const Eigen::VectorXd&, double t) { return t - path.t > 0.3; };
  NewtonSettings settings;
  settings.extrapolate = false;
  settings.max_arc_increments = 0;
  settings.max_relaxation_iterations = 0;
  std::ostringstream log;
  const StepRecord step =
      LoadStepper(settings).run(problem, path, 1, [&](const StepRecord&) {}, {log});
  ASSERT_TRUE(step.converged) << log.str();
  EXPECT_NEAR(path.x[0], 1.0, 1e-12);
  EXPECT_EQ(path.t, 1.0);
  EXPECT_EQ(step.cutbacks, 4) << log.str();
  EXPECT_EQ(step.substep_iterations.size(), 4u) << log.str();
}

TEST(ArcLengthContinuation, PassesTheFoldOfASnapThroughToTheStableUpperBranch) {
  // Two converged states on the lower branch just before the fold (a p = 0.5 at t = 0.25), then
  // the continuation asked to pass t = 0.3: along the path it turns back in t (the unstable
  // branch) and ends on the stable upper branch, an equilibrium there.
  const SnapThrough snap;
  AlgebraicProblem problem = snap.problem(LinearSolverKind::symmetric_indefinite);
  PathState path = start_at(vector({0.0, 0.0}));
  NewtonSettings settings;
  std::ostringstream log;
  for (const double t : {0.2, 0.22})
    ASSERT_TRUE(NewtonSolver(settings).solve(problem, path, t, {log}).converged) << log.str();
  ASSERT_LT(path.x[0] - 2 * snap.w, -snap.w) << "on the lower branch";
  const ContinuationResult result = ArcLengthContinuation(settings).run(
      problem, path, 0.3, 1.0, 0.125, {log, Verbosity::verbose});
  ASSERT_TRUE(result.passed) << result.failure << "\n" << log.str();
  EXPECT_LT(result.lowest, 0.22) << "the path turns back at the fold";
  EXPECT_GT(path.x[0] - 2 * snap.w, snap.w) << "on the upper branch";
  EXPECT_NEAR(snap.force(path.x[0]), snap.a * 2 * path.t, 1e-9);
}

TEST(LoadStepper, FollowsTheSnapThroughPastItsFold) {
  // The snap-through in 8 steps of p = 2t: beyond the fold (t = 0.25) every step ends on the
  // upper branch, y growing throughout.
  const SnapThrough snap;
  AlgebraicProblem problem = snap.problem(LinearSolverKind::symmetric_indefinite);
  PathState path = start_at(vector({0.0, 0.0}));
  NewtonSettings settings;
  std::ostringstream log;
  std::vector<double> y;
  const StepRecord last = LoadStepper(settings).run(
      problem, path, 8, [&](const StepRecord&) { y.push_back(path.x[0]); }, {log});
  ASSERT_TRUE(last.converged) << log.str();
  EXPECT_GT(path.x[0] - 2 * snap.w, snap.w) << "on the upper branch";
  for (std::size_t k = 1; k < y.size(); ++k)
    EXPECT_GT(y[k], y[k - 1]) << "step " << k + 1;
}

TEST(Relaxation, TakesTheSnapThroughAcrossTheFoldToTheStableState) {
  // The snap-through from its unloaded state straight to p = 1 (t = 0.5, beyond the fold): no
  // path is known on a first increment, so the relaxation goes down the energy to the upper
  // branch's state at that load.
  const SnapThrough snap;
  AlgebraicProblem problem = snap.problem(LinearSolverKind::symmetric_indefinite);
  PathState path = start_at(vector({0.0, 0.0}));
  NewtonSettings settings;
  std::ostringstream log;
  const StepRecord relaxed = Relaxation(settings).relax(problem, path, 0.5, {log});
  ASSERT_TRUE(relaxed.converged) << log.str();
  EXPECT_GT(path.x[0] - 2 * snap.w, snap.w) << "on the upper branch";
  EXPECT_NEAR(snap.force(path.x[0]), 1.0, 1e-9);
  EXPECT_EQ(path.t, 0.5);
  EXPECT_LT(path.t_before, 0.0) << "a snap is no secant for the next predictor";
}

TEST(NewtonSolver, SolvesAOneConstraintComplementarityProblemBySemiSmoothNewton) {
  // A spring k (x - d) pushed towards an obstacle at x = 0 (gap x >= 0), d = 1 - 2t: the
  // augmented Lagrangian with multiplier l, active where l_hat = l + eps x <= 0:
  // r_x = k (x - d) + [active] l_hat, r_l = [active] x + [inactive] (-l / eps). The answer:
  // x = max(d, 0), l = -k max(-d, 0); the active set is the discrete state.
  const double k = 3.0, eps = 10.0;
  auto active = [eps](const Eigen::VectorXd& x) { return x[1] + eps * x[0] <= 0; };
  AlgebraicProblem problem(
      2,
      [=](const Eigen::VectorXd& x, double t) {
        const double d = 1 - 2 * t, l_hat = x[1] + eps * x[0];
        return active(x) ? vector({k * (x[0] - d) + l_hat, x[0]})
                         : vector({k * (x[0] - d), -x[1] / eps});
      },
      [=](const Eigen::VectorXd& x, double) {
        Eigen::MatrixXd J(2, 2);
        if (active(x))
          J << k + eps, 1.0, 1.0, 0.0;
        else
          J << k, 0.0, 0.0, -1.0 / eps;
        return J;
      },
      LinearSolverKind::lu, 1);
  problem.state_of = [=](const Eigen::VectorXd& x) {
    return DiscreteState{{static_cast<char>(active(x))}, {}};
  };
  PathState path = start_at(vector({1.0, 0.0}));
  NewtonSettings settings;
  std::ostringstream log;
  const StepRecord last = LoadStepper(settings).run(
      problem, path, 4,
      [&](const StepRecord& step) {
        const double d = 1 - 2 * step.time;
        EXPECT_NEAR(path.x[0], std::max(d, 0.0), 1e-12) << "t = " << step.time;
        EXPECT_NEAR(path.x[1], -k * std::max(-d, 0.0), 1e-12) << "t = " << step.time;
        EXPECT_LE(step.iterations.size(), 4u) << log.str();
      },
      {log});
  ASSERT_TRUE(last.converged) << log.str();
  EXPECT_EQ(path.t, 1.0);
}
