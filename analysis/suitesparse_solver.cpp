// SuiteSparse adapters through Eigen (CholmodSupport, UmfPackSupport), with Eigen's own solvers as
// the fallback of a build without SuiteSparse (MORTISE_HAVE_SUITESPARSE undefined).
#include "analysis/linear_solver.hpp"

#include "geometry/error.hpp"

#ifdef MORTISE_HAVE_SUITESPARSE
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#else
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#endif

namespace mortise {
namespace {

template <class Factorization> class EigenSparseSolver final : public LinearSolver {
public:
  explicit EigenSparseSolver(std::string name) : name_(std::move(name)) {}
  void factorize(const SparseMatrix& K) override {
    if (!analyzed_) {
      solver_.analyzePattern(K);
      analyzed_ = true;
    }
    solver_.factorize(K);
    MORTISE_CHECK(solver_.info() == Eigen::Success,
                  name_ << ": the factorization failed: the tangent is singular"
                        << (name_.find("Cholesky") != std::string::npos ||
                                    name_.find("LDLT") != std::string::npos
                                ? " or not positive definite"
                                : "")
                        << ", or the factors do not fit in memory");
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) override {
    Eigen::VectorXd x = solver_.solve(b);
    MORTISE_CHECK(solver_.info() == Eigen::Success, name_ << ": the solve failed");
    return x;
  }
  std::string name() const override { return name_; }
  void reset() override { analyzed_ = false; }

private:
  Factorization solver_;
  bool analyzed_ = false;
  std::string name_;
};

} // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind) {
#ifdef MORTISE_HAVE_SUITESPARSE
  if (kind == LinearSolverKind::cholesky)
    return std::make_unique<
        EigenSparseSolver<Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>>>(
        "CHOLMOD supernodal Cholesky");
  return std::make_unique<EigenSparseSolver<Eigen::UmfPackLU<SparseMatrix>>>("UMFPACK LU");
#else
  if (kind == LinearSolverKind::cholesky)
    return std::make_unique<EigenSparseSolver<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>>>(
        "Eigen SimplicialLDLT");
  return std::make_unique<EigenSparseSolver<Eigen::SparseLU<SparseMatrix>>>("Eigen SparseLU");
#endif
}

} // namespace mortise
