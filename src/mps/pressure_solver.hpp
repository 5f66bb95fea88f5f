#pragma once
// Linear solvers for the PPE, behind one interface so that the step does not
// depend on the library: our own OpenMP CG with a Jacobi preconditioner (default,
// see docs/performance.md), and Eigen's CG with an incomplete Cholesky factor.
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "mps/ppe.hpp"

namespace mpspd::mps {

struct SolveStats {
  int iterations = 0;
  double residual = 0;  // final |b - A x| / |b|
  bool converged = false;
  bool preconditioner_built = false;  // set up from this matrix (not kept from an earlier solve)
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual std::string name() const = 0;
  /// Whether solve() reads the full rows of the matrix; if not, the upper-triangle form
  /// (PpeMatrix::has_upper) is enough and the caller may assemble only that.
  virtual bool needs_full_rows() const { return true; }
  /// Solves A x = b to |b - A x| <= tol |b|, starting from the x given (warm start).
  virtual SolveStats solve(const PpeMatrix& a, const std::vector<double>& b, std::vector<double>& x, double tol,
                           int max_iterations) = 0;
  /// Whether the next solve() may keep the preconditioner of an earlier solve instead of building
  /// it from its matrix, where the matrix's structure allows (twolevel: the coarse factor, while
  /// the aggregates are the same cells). A preconditioner of a nearby matrix is still symmetric
  /// positive definite: CG converges to the same tolerance, in a few more iterations.
  virtual void allow_reuse(bool) {}
  /// What a restarted run needs to continue with the same bits (a kept preconditioner).
  virtual void save_state(std::ostream&) const {}
  virtual void load_state(std::istream&) {}
};

/// solver "cg" with preconditioner "jacobi" | "twolevel" | "sgs" (block symmetric Gauss-Seidel)
/// | "none" (ours, parallel), or "ic" (Eigen). "twolevel" is Jacobi plus an additive coarse
/// correction, M^-1 = D^-1 + P (P^T A P)^-1 P^T, P the piecewise-constant prolongation of the
/// aggregates in PpeMatrix::group (cells of a few dp): the coarse matrix is summed from the
/// upper triangle in one pass and factorised exactly (envelope Cholesky), at every solve or,
/// where allow_reuse() lets it, kept for later solves with the same aggregates.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& solver, const std::string& preconditioner);

}  // namespace mpspd::mps
