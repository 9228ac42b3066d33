// MUMPS adapter (Debian's sequential MUMPS, libmumps-seq-dev): the symmetric indefinite LDL^T
// factorization (SYM = 2) of the contact saddle point. MUMPS takes one triangle of the matrix in
// coordinates; the pattern is analysed once (JOB = 1: ordering and symbolic factorization) and
// each tangent of that pattern only factorized (JOB = 2). Built only with MORTISE_HAVE_MUMPS.
#include "analysis/linear_solver.hpp"
#include "analysis/phase_times.hpp"
#include "core/error.hpp"

#include <dmumps_c.h>

#include <sstream>
#include <vector>

namespace mortise {
namespace {

/// The Fortran communicator MUMPS's examples pass (the sequential library ignores it).
constexpr MUMPS_INT use_comm_world = -987654;

class MumpsSymmetricSolver final : public LinearSolver {
public:
  MumpsSymmetricSolver() {
    id_.job = -1; // initialize
    id_.par = 1;  // the host works too
    id_.sym = 2;  // general symmetric: LDL^T with pivoting
    id_.comm_fortran = use_comm_world;
    dmumps_c(&id_);
    MORTISE_CHECK(id_.infog[0] >= 0,
                  name() << ": initialization failed (INFOG(1) = " << id_.infog[0] << ")");
    id_.icntl[0] = -1; // ICNTL(1-4): no messages on any stream
    id_.icntl[1] = -1;
    id_.icntl[2] = -1;
    id_.icntl[3] = 0;
    id_.icntl[6] = 7;   // ICNTL(7): the ordering chosen by MUMPS (but see factorize())
    id_.icntl[13] = 40; // ICNTL(14): 40% more workspace than estimated (pivoting fills in)
  }
  ~MumpsSymmetricSolver() override {
    id_.job = -2; // free everything
    dmumps_c(&id_);
  }
  MumpsSymmetricSolver(const MumpsSymmetricSolver&) = delete;
  MumpsSymmetricSolver& operator=(const MumpsSymmetricSolver&) = delete;

  void factorize(const SparseMatrix& K) override {
    MORTISE_CHECK(K.rows() == K.cols(), name() << ": the matrix is not square");
    // The lower triangle (row >= column), 1-based coordinates, column by column.
    std::size_t n_lower = 0;
    for (int c = 0; c < K.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(K, c); it; ++it)
        n_lower += it.row() >= c;
    if (analyzed_ && (n_lower != a_.size() || K.rows() != id_.n))
      analyzed_ = false; // (a new pattern without reset(): analyse it)
    if (!analyzed_) {
      irn_.clear();
      jcn_.clear();
      for (int c = 0; c < K.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(K, c); it; ++it)
          if (it.row() >= c) {
            irn_.push_back(static_cast<MUMPS_INT>(it.row() + 1));
            jcn_.push_back(static_cast<MUMPS_INT>(c + 1));
          }
    }
    a_.clear();
    for (int c = 0; c < K.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(K, c); it; ++it)
        if (it.row() >= c)
          a_.push_back(it.value());
    id_.n = static_cast<MUMPS_INT>(K.rows());
    id_.nnz = static_cast<MUMPS_INT8>(a_.size());
    id_.irn = irn_.data();
    id_.jcn = jcn_.data();
    id_.a = a_.data();
    if (!analyzed_) {
      const PhaseTimer timer(Phase::symbolic_factorization);
      id_.icntl[6] = 7;
      id_.job = 1;
      dmumps_c(&id_);
      check("analysis");
      // MUMPS's choice for larger systems is SCOTCH (INFOG(7) = 3), whose random generator starts
      // elsewhere at every analysis in Debian's build: the same tangent would factorize to other
      // round-off, so that a run whose path is sensitive to it (a fold) would differ from run to
      // run. PORD (4, bundled with MUMPS) is deterministic and as fast there.
      if (id_.infog[6] == 3) {
        id_.icntl[6] = 4;
        dmumps_c(&id_);
        check("analysis");
      }
      analyzed_ = true;
    }
    const PhaseTimer timer(Phase::numeric_factorization);
    // INFOG(1) = -8, -9: the workspace estimate was too small (more pivoting than foreseen):
    // twice the relaxation and again, a few times.
    for (int attempt = 0;; ++attempt) {
      id_.job = 2;
      dmumps_c(&id_);
      if ((id_.infog[0] != -8 && id_.infog[0] != -9) || attempt == 4)
        break;
      id_.icntl[13] *= 2;
    }
    check("factorization");
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& b) override {
    const PhaseTimer timer(Phase::solve);
    MORTISE_CHECK(analyzed_ && b.size() == id_.n, name() << ": solve before factorize");
    Eigen::VectorXd x = b; // (MUMPS overwrites the right-hand side with the solution)
    id_.rhs = x.data();
    id_.nrhs = 1;
    id_.lrhs = id_.n;
    id_.job = 3;
    dmumps_c(&id_);
    check("solve");
    return x;
  }

  std::string name() const override { return "MUMPS LDL^T"; }
  void reset() override { analyzed_ = false; }
  int negative_pivots() const override { return id_.infog[11]; } // INFOG(12)

private:
  void check(const char* what) const {
    const MUMPS_INT status = id_.infog[0];
    if (status >= 0)
      return;
    std::ostringstream message;
    message << name() << ": the " << what << " failed";
    if (status == -10)
      message << ": the tangent is numerically singular";
    else
      message << " (INFOG(1) = " << status << ", INFOG(2) = " << id_.infog[1]
              << "): the tangent is singular, or the factors do not fit in memory";
    throw Error(message.str());
  }

  DMUMPS_STRUC_C id_{};
  std::vector<MUMPS_INT> irn_, jcn_;
  std::vector<double> a_;
  bool analyzed_ = false;
};

} // namespace

std::string mumps_version() {
  return MUMPS_VERSION;
}

std::unique_ptr<LinearSolver> make_mumps_symmetric_solver() {
  return std::make_unique<MumpsSymmetricSolver>();
}

} // namespace mortise
