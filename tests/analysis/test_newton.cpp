// Newton's honesty and robustness: no diverging or unbalanced step reported as converged,
// tolerances that do not depend on the units, a singular tangent reported at once, the
// predictor for prescribed motions and the line search (static_solver.hpp).
#include "analysis/static_solver.hpp"
#include "geometry/constructors.hpp"
#include "geometry/refinement.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>

using namespace mortise;

namespace {

/// A unit cube of neo-Hookean (or linear elastic) material, n elements per direction, degree p.
std::vector<Body> cube(int n, int p, Material material) {
  MultiPatch model = box({0, 0, 0}, {1, 1, 1});
  for (int d = 0; d < 3; ++d)
    model.patches[0] = refine_uniformly(elevate_degree(model.patches[0], d, p - 1), d, n);
  std::vector<Body> bodies;
  bodies.push_back({"cube", discretize(model, QuadratureChoice::p_plus_1), material});
  return bodies;
}

/// Symmetry planes on the three min faces.
LoadCase symmetry_planes(const BodyDiscretization& mesh) {
  LoadCase loads;
  loads.displacements.push_back({0, mesh.boundary_nodes("xmin"), 0, 0.0, {}});
  loads.displacements.push_back({0, mesh.boundary_nodes("ymin"), 1, 0.0, {}});
  loads.displacements.push_back({0, mesh.boundary_nodes("zmin"), 2, 0.0, {}});
  return loads;
}

/// One unknown x of its own with the residual x - 1 and a tangent that lies: `first` at the
/// solve's first trial, `later` after it (a model of a wrong or ill-scaled tangent).
class LyingContribution final : public SystemContribution {
public:
  LyingContribution(double first, double later) : first_(first), later_(later) {}
  int n_unknowns() const override { return 1; }
  void begin_increment() override { starting_ = true; }
  void accept() override { starting_ = false; }
  void evaluate(const Eigen::VectorXd& x, int first, double, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    R[first] += x[first] - 1.0;
    if (K)
      K->emplace_back(first, first, starting_ ? first_ : later_);
  }

private:
  double first_, later_;
  bool starting_ = true;
};

/// One unknown x of its own with the residual atan(x - 3) and its true tangent, and a discrete
/// state like a contact active set: none, whether x > 3 (`side`: every full Newton update from
/// x = 0 overshoots to the other side, so it flips each time), or one never seen before (`fresh`:
/// the number of evaluations so far, a model of an active set that changes at every iterate).
class ArcTangent final : public SystemContribution {
public:
  enum class State { none, side, fresh };
  explicit ArcTangent(State state = State::none) : state_(state) {}
  int n_unknowns() const override { return 1; }
  void evaluate(const Eigen::VectorXd& x, int first, double, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    const double y = x[first] - 3.0;
    beyond_ = y > 0;
    ++evaluations_;
    R[first] += std::atan(y);
    if (K)
      K->emplace_back(first, first, 1.0 / (1.0 + y * y));
  }
  DiscreteState discrete_state() const override {
    switch (state_) {
    case State::side:
      return {{beyond_}, {}};
    case State::fresh:
      return {{static_cast<char>(evaluations_ % 128), static_cast<char>(evaluations_ / 128)}, {}};
    default:
      return {};
    }
  }

private:
  State state_;
  char beyond_ = 0;
  int evaluations_ = 0;
};

/// One unknown x of its own with the residual atan(x - 3) + 5 [x > 3.2] and the tangent of
/// atan: a residual that jumps up where its discrete state (which side of 3.2, as `branches`:
/// the master piece of a slave point) changes, just beyond the root (a slave point handed over
/// to the next piece of a C0 master, whose gap differs from the continued piece's).
class JumpingArcTangent final : public SystemContribution {
public:
  int n_unknowns() const override { return 1; }
  void evaluate(const Eigen::VectorXd& x, int first, double, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    const double y = x[first] - 3.0;
    beyond_ = x[first] > 3.2;
    R[first] += std::atan(y) + (beyond_ ? 5.0 : 0.0);
    if (K)
      K->emplace_back(first, first, 1.0 / (1.0 + y * y));
  }
  DiscreteState discrete_state() const override { return {{}, {beyond_ ? 1 : 0}}; }

private:
  bool beyond_ = false;
};

/// One unknown x of its own that follows the time, residual x - t, but whose residual is not a
/// number where an increment exceeds `largest` (x - t > largest at the solve's start): a model
/// of a step that converges only when cut back.
class FragileContribution final : public SystemContribution {
public:
  explicit FragileContribution(double largest) : largest_(largest) {}
  int n_unknowns() const override { return 1; }
  void begin_increment() override { starting_ = true; }
  void accept() override { starting_ = false; }
  void evaluate(const Eigen::VectorXd& x, int first, double time, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    if (starting_)
      start_ = x[first];
    R[first] +=
        time - start_ > largest_ ? std::numeric_limits<double>::quiet_NaN() : x[first] - time;
    if (K)
      K->emplace_back(first, first, 1.0);
  }

private:
  double largest_, start_ = 0.0;
  bool starting_ = true;
};

/// A softening spring on one displacement dof, force -c u (an unstable state where c exceeds
/// the solid's stiffness there), and one unknown y of its own with the residual -y, like an
/// inactive contact multiplier (one negative eigenvalue of a stable saddle point); beyond t = 0.5
/// the residual after the first update is not a number, so a step past it fails after every
/// cutback (each attempt factorizes the tangent at its start).
class SofteningContribution final : public SystemContribution {
public:
  SofteningContribution(int dof, double c) : dof_(dof), c_(c) {}
  int n_unknowns() const override { return 1; }
  void begin_increment() override { starting_ = true; }
  void accept() override { starting_ = false; }
  void evaluate(const Eigen::VectorXd& x, int first, double time, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    R[dof_] += -c_ * x[dof_];
    R[first] += time > 0.5 && !starting_ ? std::numeric_limits<double>::quiet_NaN() : -x[first];
    if (K) {
      K->emplace_back(dof_, dof_, -c_);
      K->emplace_back(first, first, -1.0);
    }
  }

private:
  int dof_;
  double c_;
  bool starting_ = true;
};

/// A snapping spring between a free displacement dof y and a prescribed one x_p: the energy
/// c H(y) - (a x_p + q) y with H' = h(y - 2w) + 2 w^3, h(s) = s^3 - 3 w^2 s, so that
/// R_y = c (h(s) + 2 w^3) - a x_p - q. Its equilibrium path y(x_p) is an S: stable for
/// s < -w and s > w, unstable between; under a growing x_p the lower branch ends at a fold
/// (s = -w, a x_p + q = 4 c w^3) and the upper one begins at a x_p + q = 0 (s = w).
class SnappingSpring final : public SystemContribution {
public:
  SnappingSpring(int free_dof, int prescribed_dof, double c, double w, double a, double q)
      : y_(free_dof), p_(prescribed_dof), c_(c), w_(w), a_(a), q_(q) {}
  int n_unknowns() const override { return 0; }
  void evaluate(const Eigen::VectorXd& x, int, double, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    const double s = x[y_] - 2 * w_;
    R[y_] += c_ * (s * s * s - 3 * w_ * w_ * s + 2 * w_ * w_ * w_) - a_ * x[p_] - q_;
    R[p_] += -a_ * x[y_];
    if (K) {
      K->emplace_back(y_, y_, c_ * (3 * s * s - 3 * w_ * w_));
      K->emplace_back(y_, p_, -a_);
      K->emplace_back(p_, y_, -a_);
    }
  }

private:
  int y_, p_;
  double c_, w_, a_, q_;
};

/// One unknown x of its own with the residual x - 1 while it holds a discrete state against its
/// rule, x - 2 once release_held() has let go of it (a model of a contact point kept from
/// cycling). Records whether the trial after the release replaced the one that held (no
/// accept() between them).
class HoldingContribution final : public SystemContribution {
public:
  int n_unknowns() const override { return 1; }
  void accept() override { trial_since_release_ = false; }
  void evaluate(const Eigen::VectorXd& x, int first, double, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    replaced_after_release_ = replaced_after_release_ || trial_since_release_;
    R[first] += x[first] - (released_ ? 2.0 : 1.0);
    if (K)
      K->emplace_back(first, first, 1.0);
  }
  bool release_held() override {
    ++asked_;
    const bool held = !released_;
    trial_since_release_ = held;
    released_ = true;
    return held;
  }
  int asked() const { return asked_; }
  bool replaced_after_release() const { return replaced_after_release_; }

private:
  bool released_ = false, replaced_after_release_ = false, trial_since_release_ = false;
  int asked_ = 0;
};

/// One unknown x of its own with the residual x - t, not a number beyond t = `largest`, that
/// records the transactions it is asked for, a letter each: b(egin), e(valuate), a(ccept),
/// c(ommit), r(oll back).
class RecordingContribution final : public SystemContribution {
public:
  explicit RecordingContribution(double largest) : largest_(largest) {}
  int n_unknowns() const override { return 1; }
  void begin_increment() override { transactions += 'b'; }
  void evaluate(const Eigen::VectorXd& x, int first, double time, Eigen::VectorXd& R,
                std::vector<Eigen::Triplet<double>>* K) override {
    transactions += 'e';
    R[first] += time > largest_ ? std::numeric_limits<double>::quiet_NaN() : x[first] - time;
    if (K)
      K->emplace_back(first, first, 1.0);
  }
  void accept() override { transactions += 'a'; }
  void commit() override { transactions += 'c'; }
  void roll_back() override { transactions += 'r'; }
  std::string transactions;

private:
  double largest_;
};

LoadCase clamped(const BodyDiscretization& mesh) {
  LoadCase loads;
  std::vector<int> all(mesh.n_nodes());
  for (int a = 0; a < mesh.n_nodes(); ++a)
    all[a] = a;
  for (int i = 0; i < 3; ++i)
    loads.displacements.push_back({0, all, i, 0.0, {}});
  return loads;
}

} // namespace

TEST(Newton, ADivergingIterationIsNeverReportedAsConverged) {
  // The first update takes the extra unknown to 1e9 (|r| from 1 to 1e9); the tangent is then
  // 1e30, so |du . r| is 1e-12 of the first energy: an energy test alone would call it converged.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  for (const int line_search : {0, 4}) {
    NewtonSettings settings;
    settings.max_line_search = line_search;
    StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
    LyingContribution lying(1e-9, 1e30);
    solver.add_contribution(lying);
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    EXPECT_FALSE(step.converged) << log.str();
    if (line_search == 0) { // (with the line search the update is damped below the bound)
      EXPECT_NE(step.failure.find("diverges"), std::string::npos) << step.failure;
    }
  }
}

TEST(Newton, TheEnergyCriterionNeverAcceptsAResidualAboveTheFirst) {
  // |r| stays at 99 after the first update, damped once (to 0.1); the huge later tangent makes
  // every |du . r| tiny.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  NewtonSettings settings;
  settings.max_line_search = 1;
  StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
  LyingContribution lying(1e-3, 1e30);
  solver.add_contribution(lying);
  std::ostringstream log;
  const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
  EXPECT_FALSE(step.converged) << log.str();
  EXPECT_NE(step.failure.find("no convergence"), std::string::npos) << step.failure;
}

TEST(Newton, ToleranceIsIndependentOfTheUnits) {
  // The same stretch with E = 1 and E = 1e-300: the same iterations, and the reaction scaled by E
  // (with an absolute tolerance, or a norm that underflows, the tiny E would "converge" at once).
  double reaction_1 = 0.0;
  std::size_t iterations_1 = 0;
  for (const double E : {1.0, 1e-300}) {
    const LameParameters lame = LameParameters::from_young_poisson(E, 0.3);
    const std::vector<Body> bodies = cube(2, 2, NeoHookean{lame});
    LoadCase loads = symmetry_planes(bodies[0].mesh);
    loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("xmax"), 0, 0.3, {}});
    StaticSolver solver(bodies, loads, NewtonSettings{});
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    ASSERT_TRUE(step.converged) << step.failure << "\n" << log.str();
    const double reaction = solver.face_reaction(0, "xmax").x() / E;
    if (E == 1.0) {
      reaction_1 = reaction;
      iterations_1 = step.iterations.size();
      EXPECT_GE(iterations_1, 4u);
    } else {
      EXPECT_EQ(step.iterations.size(), iterations_1) << log.str();
      EXPECT_NEAR(reaction, reaction_1, 1e-9 * reaction_1);
    }
  }
}

TEST(Newton, AnUnrestrainedBodyIsReportedAtOnce) {
  // A traction on a cube held by nothing: the tangent is singular whatever the step size, so the
  // run stops before its first attempt instead of bisecting.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(2, 1, LinearElastic{lame});
  LoadCase loads;
  FaceLoad load;
  load.kind = FaceLoad::Kind::traction;
  load.face = "xmax";
  load.vector = Eigen::Vector3d(1e-3, 0, 0);
  loads.face_loads.push_back(load);
  StaticSolver solver(bodies, loads, NewtonSettings{});
  std::ostringstream log;
  const StepRecord last = solver.run(
      1, [](const StepRecord&) {}, Verbosity::normal, log);
  EXPECT_FALSE(last.converged);
  EXPECT_TRUE(last.fatal);
  EXPECT_EQ(last.cutbacks, 0);
  EXPECT_NE(last.failure.find("can move as a rigid body"), std::string::npos) << last.failure;
}

TEST(Newton, ThePredictorCarriesTheFreeDofsAlongWithAPrescribedMotion) {
  // The xmax face of a cube of 4 elements is pushed to x = 0.55 in one step, no cutback. Left
  // where they were, the free nodes of the next layer (x = 0.75) would be beyond the face: every
  // element of that layer inverted at once. The predictor moves them with the face.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(4, 1, NeoHookean{lame});
  LoadCase loads = symmetry_planes(bodies[0].mesh);
  loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("xmax"), 0, -0.45, {}});
  NewtonSettings settings;
  settings.max_cutbacks = 0;
  StaticSolver solver(bodies, loads, settings);
  std::ostringstream log;
  const StepRecord last = solver.run(
      1, [](const StepRecord&) {}, Verbosity::verbose, log);
  ASSERT_TRUE(last.converged) << last.failure << "\n" << log.str();
  EXPECT_LE(last.iterations.size(), 8u) << log.str();
  // Homogeneous compression: the node at x = 0.75 ends at 0.75 * 0.55.
  const BodyDiscretization& mesh = bodies[0].mesh;
  for (int a = 0; a < mesh.n_nodes(); ++a)
    EXPECT_NEAR(mesh.reference_nodes(a, 0) + solver.displacement()[solver.dofs().dof(0, a, 0)],
                0.55 * mesh.reference_nodes(a, 0), 1e-9);
}

TEST(Newton, TheLineSearchTamesAnUpdateThatOvershoots) {
  // An extra unknown with the residual atan(x - 3) from x = 0: full Newton updates overshoot
  // further each time (12.5, -133, ...), shortened ones reach the root's basin at once.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  bool converged[2] = {false, false};
  for (const int line_search : {0, 4}) {
    NewtonSettings settings;
    settings.max_line_search = line_search;
    StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
    ArcTangent residual;
    solver.add_contribution(residual);
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    converged[line_search ? 1 : 0] = step.converged;
    if (line_search) {
      ASSERT_TRUE(step.converged) << step.failure << "\n" << log.str();
      EXPECT_NEAR(solver.displacement()[solver.contribution_offset(0)], 3.0, 1e-10);
      EXPECT_NE(log.str().find("line search"), std::string::npos) << log.str();
      EXPECT_LE(step.iterations.size(), 8u) << log.str();
    }
  }
  EXPECT_FALSE(converged[0]) << "the case does not need a line search";
}

TEST(Newton, AReturnToAnEarlierActiveSetMustDecreaseTheResidual) {
  // Updates that change the discrete state pass the line search; atan(x - 3) from x = 0 flips it
  // every iteration (12.5, -133, ...), so without the anti-cycling rule every update passes and
  // Newton diverges. With it the second flip returns to a state seen before and is damped.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  bool converged[2] = {false, false};
  for (const bool end_cycling : {false, true}) {
    NewtonSettings settings;
    settings.end_cycling = end_cycling;
    settings.branch_growth = std::numeric_limits<double>::infinity(); // this rule alone
    StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
    ArcTangent residual(ArcTangent::State::side);
    solver.add_contribution(residual);
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    converged[end_cycling ? 1 : 0] = step.converged;
    if (end_cycling) {
      ASSERT_TRUE(step.converged) << step.failure << "\n" << log.str();
      EXPECT_NEAR(solver.displacement()[solver.contribution_offset(0)], 3.0, 1e-10);
      EXPECT_LE(step.iterations.size(), 10u) << log.str();
    }
  }
  EXPECT_FALSE(converged[0]) << "the case does not cycle without the rule";
}

TEST(Newton, ANewActiveSetWhoseResidualGrowsIsDamped) {
  // atan(x - 3) from x = 0 with an active set that is new at every iterate: the anti-cycling
  // rule never applies, every update passes as a new branch and Newton diverges (12.5, -133,
  // ...); the growth rule damps the updates that raise |r| above its start.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  bool converged[2] = {false, false};
  for (const double growth : {std::numeric_limits<double>::infinity(), 1.0}) {
    NewtonSettings settings;
    settings.branch_growth = growth;
    StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
    ArcTangent residual(ArcTangent::State::fresh);
    solver.add_contribution(residual);
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    converged[growth == 1.0 ? 1 : 0] = step.converged;
    if (growth == 1.0) {
      ASSERT_TRUE(step.converged) << step.failure << "\n" << log.str();
      EXPECT_NEAR(solver.displacement()[solver.contribution_offset(0)], 3.0, 1e-10);
      EXPECT_LE(step.iterations.size(), 10u) << log.str();
    }
  }
  EXPECT_FALSE(converged[0]) << "the case does not diverge without the rule";
}

TEST(Newton, ATrialOnAnotherMasterPieceHalvesTheStep) {
  // atan(x - 3) + 5 [x > 3.2] from x = 0: every full update overshoots beyond the jump, where
  // |r| exceeds its start (the growth rule damps it). The quadratic model through that residual
  // takes its bound 0.1 each time, and Newton creeps up on the root; halving lands before the
  // jump after two halvings (x = 3.12).
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  std::array<std::size_t, 2> iterations{};
  for (const bool halve : {false, true}) {
    NewtonSettings settings;
    settings.halve_across_branches = halve;
    StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
    JumpingArcTangent residual;
    solver.add_contribution(residual);
    std::ostringstream log;
    const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
    ASSERT_TRUE(step.converged) << step.failure << "\n" << log.str();
    EXPECT_NEAR(solver.displacement()[solver.contribution_offset(0)], 3.0, 1e-10);
    iterations[halve] = step.iterations.size();
  }
  EXPECT_LE(iterations[1], 6u);
  EXPECT_GE(iterations[0], iterations[1] + 3) << "the case does not need the rule";
}

TEST(Newton, TheExtrapolatingPredictorStartsASteadyMotionNearItsAnswer) {
  // A neo-Hookean cube stretched to 1.6 in 6 equal steps: from the second step on, the last two
  // states extrapolated to the step's time are much nearer the answer than the tangent predictor
  // from the last state alone: the first iterate's residual is far smaller. (The iteration
  // counts stay: convergence is relative to the predictor's right-hand side.)
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(2, 2, NeoHookean{lame});
  LoadCase loads = symmetry_planes(bodies[0].mesh);
  loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("xmax"), 0, 0.6, {}});
  std::array<std::vector<double>, 2> first_residual;
  std::array<Eigen::VectorXd, 2> answers;
  for (const bool extrapolate : {false, true}) {
    NewtonSettings settings;
    settings.extrapolate = extrapolate;
    settings.max_cutbacks = 0;
    StaticSolver solver(bodies, loads, settings);
    std::ostringstream log;
    const StepRecord last = solver.run(
        6,
        [&](const StepRecord& s) {
          ASSERT_GE(s.iterations.size(), 2u);
          first_residual[extrapolate].push_back(s.iterations[1].residual);
        },
        Verbosity::verbose, log);
    ASSERT_TRUE(last.converged) << last.failure << "\n" << log.str();
    answers[extrapolate] = solver.displacement();
  }
  ASSERT_EQ(first_residual[0].size(), 6u);
  EXPECT_DOUBLE_EQ(first_residual[1][0], first_residual[0][0]); // one state only: the same start
  for (std::size_t s = 1; s < 6; ++s)
    EXPECT_LT(first_residual[1][s], 0.1 * first_residual[0][s])
        << "step " << s + 1 << ": " << first_residual[1][s] << " against " << first_residual[0][s];
  EXPECT_LT((answers[1] - answers[0]).norm(), 1e-9 * answers[0].norm());
}

TEST(Newton, AHeldDiscreteStateIsLetGoBeforeTheSolveConverges) {
  // The contribution converges at once on its held state (x = 1); the solver must ask it to let
  // go, evaluate again at the same state (replacing the evaluation) and converge to x = 2.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  StaticSolver solver(bodies, clamped(bodies[0].mesh), NewtonSettings{});
  HoldingContribution holding;
  solver.add_contribution(holding);
  std::ostringstream log;
  const StepRecord step = solver.solve_to(1.0, Verbosity::verbose, log);
  ASSERT_TRUE(step.converged) << log.str();
  const int own = static_cast<int>(solver.displacement().size()) - 1;
  EXPECT_NEAR(solver.displacement()[own], 2.0, 1e-12) << log.str();
  EXPECT_EQ(holding.asked(), 2);
  EXPECT_TRUE(holding.replaced_after_release());
  // The evaluation after the release starts the next update: it is no trial of the last one,
  // so no line search goes back along the update that reached the held state.
  EXPECT_EQ(log.str().find("line search"), std::string::npos) << log.str();
  EXPECT_EQ(step.iterations.size(), 3u) << log.str(); // r_0, the held state, x = 2
}

TEST(Newton, AStepCutBackReportsTheIterationsOfEveryIncrement) {
  // Two steps of 0.5 whose increments may not exceed 0.3: each is solved as two increments of
  // 0.25 (one cutback), one iteration each, and ends exactly at its target. (The residual that
  // is not a number at the start of a too large increment is cut back, not taken for a singular
  // tangent, which would end the run.)
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  NewtonSettings settings;
  settings.extrapolate = false;
  StaticSolver solver(bodies, clamped(bodies[0].mesh), settings);
  FragileContribution fragile(0.3);
  solver.add_contribution(fragile);
  std::vector<StepRecord> steps;
  std::ostringstream log;
  const StepRecord last = solver.run(
      2, [&](const StepRecord& s) { steps.push_back(s); }, Verbosity::verbose, log);
  ASSERT_TRUE(last.converged) << last.failure << "\n" << log.str();
  ASSERT_EQ(steps.size(), 2u);
  for (const StepRecord& s : steps) {
    EXPECT_EQ(s.cutbacks, 1);
    EXPECT_EQ(s.substep_iterations, (std::vector<int>{1, 1})) << log.str();
  }
  EXPECT_EQ(steps[0].time, 0.5);
  EXPECT_EQ(steps[1].time, 1.0);
  EXPECT_NEAR(solver.displacement()[solver.contribution_offset(0)], 1.0, 1e-12);
}

TEST(Newton, AnIncrementThatFallsShortOfTheStepByRoundingEndsAtIt) {
  // Increments halved and doubled add up to a step's end only up to rounding: an increment that
  // ends 1e-14 before it ends at it, instead of leaving a sliver for a solve of its own.
  const double nominal = 1.0 / 52, target = 18.0 / 52, dt = nominal / 32;
  EXPECT_EQ(increment_end(target - dt - 1e-14, dt, target, nominal), target);
  EXPECT_DOUBLE_EQ(increment_end(target - 2 * dt, dt, target, nominal), target - 2 * dt + dt);
  EXPECT_EQ(increment_end(target - dt / 2, dt, target, nominal), target);
}

TEST(Newton, AStepThatFailsFromAnUnstableStateSaysSo) {
  // The cube's state at t = 0.5 (a stretch along x) with a softening spring stronger than the
  // solid on one free dof: the tangent has one negative eigenvalue more than the contribution's
  // unknowns, which MUMPS's LDL^T counts; the step beyond, which cannot converge, says so.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  LoadCase loads = symmetry_planes(bodies[0].mesh);
  loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("xmax"), 0, 0.01, {}});
  int corner = 0; // the node at (1, 1, 1): its y is free
  bodies[0].mesh.reference_nodes.rowwise().sum().maxCoeff(&corner);
  const int free_dof = 3 * corner + 1;
  for (const double c : {0.0, 100.0}) {
    NewtonSettings settings;
    settings.max_cutbacks = 2;
    settings.max_relaxation_iterations = 0;
    StaticSolver solver(bodies, loads, settings);
    SofteningContribution spring(free_dof, c);
    solver.add_contribution(spring);
    if (solver.linear_solver_name() != "MUMPS LDL^T")
      GTEST_SKIP() << "the inertia is counted by MUMPS only; this build solves with "
                   << solver.linear_solver_name();
    std::ostringstream log;
    const StepRecord last = solver.run(
        2, [](const StepRecord&) {}, Verbosity::verbose, log);
    ASSERT_FALSE(last.converged) << log.str();
    EXPECT_EQ(last.step, 2);
    EXPECT_EQ(last.unstable_directions, c > 0 ? 1 : 0) << log.str();
    EXPECT_EQ(last.failure.find("unstable") != std::string::npos, c > 0) << last.failure;
  }
}

/// The snapping spring on a soft cube's corner of the two tests below: the cube (E = 1e-3)
/// stretched along x by 0.01 t, the spring on the free y of its corner (1, 1, 1) driven by that
/// corner's prescribed x; with c = 1000, w = 0.1, a x_p + q = 10 t - 2.5 the lower branch ends at
/// the fold t = 0.65 (in step 3 of 4), the upper one starts at t = 0.25. The cube's forces are
/// 1e-6 of the spring's.
struct SnappingCorner {
  static constexpr double c = 1000, w = 0.1, a = 1000, q = -2.5;
  std::vector<Body> bodies =
      cube(1, 1, LinearElastic{LameParameters::from_young_poisson(1e-3, 0.3)});
  LoadCase loads = symmetry_planes(bodies[0].mesh);
  int corner = 0;
  SnappingCorner() {
    loads.displacements.push_back({0, bodies[0].mesh.boundary_nodes("xmax"), 0, 0.01, {}});
    bodies[0].mesh.reference_nodes.rowwise().sum().maxCoeff(&corner);
  }
  int y_dof() const { return 3 * corner + 1; }
  SnappingSpring spring() const { return {y_dof(), 3 * corner, c, w, a, q}; }
  /// The corner's y on the upper branch at t: s + 2 w, s the upper root of
  /// s^3 - 3 w^2 s + 2 w^3 = (a 0.01 t + q) / c.
  double upper_y(double t) const {
    double s = 2 * w;
    for (int k = 0; k < 50; ++k)
      s -= (s * s * s - 3 * w * w * s + 2 * w * w * w - (a * 0.01 * t + q) / c) /
           (3 * s * s - 3 * w * w);
    return s + 2 * w;
  }
};

TEST(Newton, AContinuationAlongThePathPassesAFoldWhereTheSolidSnaps) {
  // Displacement control stops at the fold whatever the cutbacks; the continuation goes back
  // along the unstable branch to t = 0.25, where the upper one starts, and the steps go on along
  // it from there to the upper root at t = 1.
  const SnappingCorner model;
  for (const int arc : {0, 40}) {
    NewtonSettings settings;
    settings.max_arc_increments = arc;
    settings.max_relaxation_iterations = 0; // (the continuation alone)
    StaticSolver solver(model.bodies, model.loads, settings);
    SnappingSpring spring = model.spring();
    solver.add_contribution(spring);
    std::vector<StepRecord> steps;
    std::ostringstream log;
    const StepRecord last = solver.run(
        4, [&](const StepRecord& step) { steps.push_back(step); }, Verbosity::verbose, log);
    if (arc == 0) {
      EXPECT_FALSE(last.converged);
      EXPECT_EQ(last.step, 3) << log.str();
      continue;
    }
    ASSERT_TRUE(last.converged) << last.failure << "\n" << log.str();
    ASSERT_EQ(steps.size(), 4u);
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(steps[k].time, (k + 1) / 4.0);
    EXPECT_EQ(steps[1].arc_increments, 0);
    EXPECT_GT(steps[2].arc_increments, 0) << log.str();
    EXPECT_EQ(steps[3].arc_increments, 0);
    EXPECT_NEAR(solver.displacement()[model.y_dof()], model.upper_y(1.0), 1e-4);
    EXPECT_NE(log.str().find("unstable"), std::string::npos) << log.str(); // (the way back)
  }
}

TEST(Newton, ARelaxationCrossesTheSnapToTheStableBranch) {
  // Without the continuation: past the fold no increment converges, and the relaxation's damped
  // updates go down the energy from the last converged state to the upper branch at the step's
  // end (t = 0.75); the steps go on along it.
  const SnappingCorner model;
  for (const int relaxation : {0, 300}) {
    NewtonSettings settings;
    settings.max_arc_increments = 0;
    settings.max_relaxation_iterations = relaxation;
    StaticSolver solver(model.bodies, model.loads, settings);
    SnappingSpring spring = model.spring();
    solver.add_contribution(spring);
    std::vector<StepRecord> steps;
    std::vector<double> y;
    std::ostringstream log;
    const StepRecord last = solver.run(
        4,
        [&](const StepRecord& step) {
          steps.push_back(step);
          y.push_back(solver.displacement()[model.y_dof()]);
        },
        Verbosity::verbose, log);
    if (relaxation == 0) {
      EXPECT_FALSE(last.converged);
      EXPECT_EQ(last.step, 3) << log.str();
      continue;
    }
    ASSERT_TRUE(last.converged) << last.failure << "\n" << log.str();
    ASSERT_EQ(steps.size(), 4u);
    EXPECT_EQ(steps[1].relaxation_iterations, 0);
    EXPECT_GT(steps[2].relaxation_iterations, 0) << log.str();
    EXPECT_EQ(steps[2].arc_increments, 0);
    EXPECT_EQ(steps[3].relaxation_iterations, 0);
    EXPECT_EQ(steps[2].time, 0.75);
    EXPECT_NEAR(y[2], model.upper_y(0.75), 1e-4) << log.str();
    EXPECT_NEAR(y[3], model.upper_y(1.0), 1e-4);
  }
}

TEST(Newton, ASolveTalksToItsContributionsInTransactions) {
  // A converged solve: begun, its first trial accepted as the start of the update, the second
  // accepted as converged and committed. A failed one (the residual is not a number, from the
  // extrapolating predictor's start and from the converged state's) is rolled back.
  const LameParameters lame = LameParameters::from_young_poisson(1.0, 0.3);
  const std::vector<Body> bodies = cube(1, 1, LinearElastic{lame});
  StaticSolver solver(bodies, clamped(bodies[0].mesh), NewtonSettings{});
  RecordingContribution recording(0.7);
  solver.add_contribution(recording);
  std::ostringstream log;
  ASSERT_TRUE(solver.solve_to(0.5, Verbosity::verbose, log).converged) << log.str();
  EXPECT_EQ(recording.transactions, "beaeac");
  recording.transactions.clear();
  EXPECT_FALSE(solver.solve_to(1.0, Verbosity::verbose, log).converged) << log.str();
  EXPECT_EQ(recording.transactions, "beer"); // (the extrapolated start, then u_n again)
  const int own = static_cast<int>(solver.displacement().size()) - 1;
  EXPECT_EQ(solver.displacement()[own], 0.5) << "the converged state stays";
}
