#pragma once
// Sparse direct solvers behind one small interface. The SuiteSparse adapters (CHOLMOD supernodal
// Cholesky, UMFPACK LU) live in suitesparse_solver.cpp, the MUMPS adapter (symmetric indefinite
// LDL^T) in mumps_solver.cpp; a build without SuiteSparse falls back to Eigen's own
// SimplicialLDLT and SparseLU, one without MUMPS to LU for symmetric indefinite systems. The
// symbolic analysis is done once per sparsity pattern (on the first factorization) and reused
// across Newton iterations and steps.

#include "analysis/assembly.hpp"

#include <memory>
#include <string>

namespace mortise {

enum class LinearSolverKind {
  cholesky,             ///< symmetric positive definite systems (the solid without contact)
  symmetric_indefinite, ///< symmetric saddle points (contact without follower loads): LDL^T
  lu                    ///< general systems (follower loads make the tangent unsymmetric)
};

class LinearSolver {
public:
  virtual ~LinearSolver() = default;
  /// Factorizes K (its pattern analyzed once, on the first call); throws mortise::Error if the
  /// factorization fails (for Cholesky: K is not positive definite).
  virtual void factorize(const SparseMatrix& K) = 0;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& b) = 0;
  virtual std::string name() const = 0;
  /// Forget the analyzed pattern (call when the pattern changes).
  virtual void reset() = 0;
  /// After factorize(): the number of negative pivots of the LDL^T factorization, i.e. of
  /// negative eigenvalues of K (Sylvester's law of inertia), where the solver counts them
  /// (MUMPS: INFOG(12)); -1 where it does not.
  virtual int negative_pivots() const { return -1; }
};

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind);

/// OpenBLAS's idle threads wait for the next call spinning on sched_yield for 2^28 cycles
/// (about 0.1 s) before they sleep: most of a core beside every factorization and solve of
/// MUMPS or CHOLMOD (a fifth to a third of a run's CPU). Unless the user set
/// OPENBLAS_THREAD_TIMEOUT, this sets it to 2^16 cycles (tens of microseconds, longer than the
/// gaps between a factorization's calls) and has OpenBLAS take it: call it before any solve.
/// Without OpenBLAS it does nothing. (libgomp's idle threads sleep on their own: its default
/// policy spins briefly, then waits on a futex.)
void let_idle_blas_threads_sleep();

/// The sparse direct solver libraries of this build and their versions (for --version).
std::string linear_solver_libraries();

} // namespace mortise
