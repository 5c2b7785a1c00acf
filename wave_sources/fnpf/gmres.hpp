#pragma once
// Restarted GMRES(m) with right preconditioning (Saad & Schultz 1986; Saad, "Iterative methods for
// sparse linear systems", 2nd ed., alg. 9.5): solves A x = b for x, with A and the preconditioner
// M^-1 given as products, stopping when ||b - A x|| <= tol ||b|| (the true residual, since right
// preconditioning leaves it unscaled). x holds the initial guess on entry.

#include <functional>
#include <vector>

namespace wavebroker::waves::fnpf {

struct GmresResult {
  int iterations = 0;        ///< Krylov vectors built, all restarts together
  double residual = 0.0;     ///< final ||b - A x|| / ||b|| (0 when b = 0)
  bool converged = false;
};

using LinearMap = std::function<void(const double* in, double* out)>;

class Gmres {
 public:
  Gmres(int n, int restart) : n_(n), m_(restart) {}

  GmresResult solve(const LinearMap& a, const LinearMap& m_inv, const double* b, double* x,
                    double tol, int max_iterations);

 private:
  int n_, m_;
  std::vector<std::vector<double>> v_;   // Krylov basis, m + 1 vectors
  std::vector<std::vector<double>> z_;   // M^-1 v_j (flexible form: kept, not recomputed)
  std::vector<double> h_, cs_, sn_, g_, y_, r_, w_;
};

}  // namespace wavebroker::waves::fnpf
