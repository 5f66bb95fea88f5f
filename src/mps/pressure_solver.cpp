#include "mps/pressure_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>
#include <stdexcept>

namespace mpspd::mps {

namespace {

/// Preconditioned conjugate gradients; the loops are fused so that one iteration
/// reads the matrix once and the vectors three times. Reductions use a static
/// schedule: the same result for the same thread count.
class OwnCg : public PressureSolver {
 public:
  explicit OwnCg(bool jacobi) : jacobi_(jacobi) {}
  std::string name() const override { return jacobi_ ? "cg+jacobi" : "cg"; }

  SolveStats solve(const PpeMatrix& a, const std::vector<double>& b, std::vector<double>& x, double tol,
                   int max_iterations) override {
    const std::int64_t n = std::int64_t(a.n);
    SolveStats st;
    r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n), inv_.resize(n);
    double bb = 0;
#pragma omp parallel for schedule(static) reduction(+ : bb)
    for (std::int64_t i = 0; i < n; ++i) {
      bb += b[i] * b[i];
      inv_[i] = jacobi_ ? 1.0 / a.diag[i] : 1.0;
    }
    if (n == 0) return st.converged = true, st;
    if (bb == 0) {
      std::fill(x.begin(), x.end(), 0.0);
      return st.converged = true, st;
    }
    const double stop2 = tol * tol * bb;
    a.multiply(x.data(), q_.data());
    double rz = 0, rr = 0;
#pragma omp parallel for schedule(static) reduction(+ : rz, rr)
    for (std::int64_t i = 0; i < n; ++i) {
      r_[i] = b[i] - q_[i];
      z_[i] = inv_[i] * r_[i];
      p_[i] = z_[i];
      rz += r_[i] * z_[i];
      rr += r_[i] * r_[i];
    }
    int it = 0;
    while (rr > stop2 && it < max_iterations) {
      double pq = 0;
#pragma omp parallel for schedule(static) reduction(+ : pq)
      for (std::int64_t i = 0; i < n; ++i) {
        double s = a.diag[i] * p_[i];
        for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e) s += double(a.val[e]) * p_[a.col[e]];
        q_[i] = s;
        pq += p_[i] * s;
      }
      if (!(pq > 0)) break;  // breakdown: not positive definite (should not happen)
      const double alpha = rz / pq;
      double rz_new = 0, rr_new = 0;
#pragma omp parallel for schedule(static) reduction(+ : rz_new, rr_new)
      for (std::int64_t i = 0; i < n; ++i) {
        x[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
        z_[i] = inv_[i] * r_[i];
        rz_new += r_[i] * z_[i];
        rr_new += r_[i] * r_[i];
      }
      const double beta = rz_new / rz;
      rz = rz_new, rr = rr_new;
#pragma omp parallel for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) p_[i] = z_[i] + beta * p_[i];
      ++it;
    }
    st.iterations = it;
    st.residual = std::sqrt(rr / bb);
    st.converged = rr <= stop2;
    return st;
  }

 private:
  bool jacobi_;
  std::vector<double> r_, z_, p_, q_, inv_;
};

/// Eigen's CG with an incomplete Cholesky (IC with shift, AMD ordering) preconditioner.
/// The factorisation is sequential; it is here for the comparison in docs/performance.md.
class EigenIcCg : public PressureSolver {
 public:
  std::string name() const override { return "eigen-cg+ic"; }
  SolveStats solve(const PpeMatrix& a, const std::vector<double>& b, std::vector<double>& x, double tol,
                   int max_iterations) override {
    SolveStats st;
    const Eigen::Index n = Eigen::Index(a.n);
    if (n == 0) return st.converged = true, st;
    trip_.clear();
    trip_.reserve(a.nonzeros());
    for (Eigen::Index i = 0; i < n; ++i) {
      trip_.emplace_back(i, i, a.diag[i]);
      for (std::uint32_t e = a.start[i]; e < a.end[i]; ++e) trip_.emplace_back(i, Eigen::Index(a.col[e]), a.val[e]);
    }
    m_.resize(n, n);
    m_.setFromTriplets(trip_.begin(), trip_.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(tol);
    cg.setMaxIterations(max_iterations);
    cg.compute(m_);
    Eigen::Map<const Eigen::VectorXd> bv(b.data(), n);
    Eigen::Map<Eigen::VectorXd> xv(x.data(), n);
    Eigen::VectorXd guess = xv;
    xv = cg.solveWithGuess(bv, guess);
    st.iterations = int(cg.iterations());
    st.residual = cg.error();
    st.converged = cg.info() == Eigen::Success;
    return st;
  }

 private:
  std::vector<Eigen::Triplet<double>> trip_;
  Eigen::SparseMatrix<double> m_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& solver, const std::string& pre) {
  if (solver != "cg") throw std::invalid_argument("unknown PPE solver '" + solver + "' (cg)");
  if (pre == "jacobi") return std::make_unique<OwnCg>(true);
  if (pre == "none") return std::make_unique<OwnCg>(false);
  if (pre == "ic") return std::make_unique<EigenIcCg>();
  throw std::invalid_argument("unknown PPE preconditioner '" + pre + "' (jacobi, none, ic)");
}

}  // namespace mpspd::mps
