// Small dense linear algebra for the analysis: weighted least squares through normal equations.
#pragma once

#include <vector>

namespace rwtacho::numeric {

/// Accumulates A^T W A and A^T W y row by row (sparse rows) and solves by Cholesky with a tiny
/// ridge, so that a rank-deficient design (e.g. a speed basis that duplicates another) still
/// gives the minimum-norm-like solution instead of failing.
class NormalEquations {
 public:
  explicit NormalEquations(int n)
      : n_(n),
        a_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0),
        b_(static_cast<std::size_t>(n), 0.0) {}
  /// Adds weight * (val . x[idx] - y)^2. A is kept in its lower triangle (and the diagonal):
  /// the Cholesky factorisation reads nothing else.
  void addSparse(const int* idx, const double* val, int nnz, double weight, double y);
  /// Adds weight * |x - x0|^2 (a proximal term: stay near x0 where the rows leave x free).
  void addProximal(const std::vector<double>& x0, double weight);
  /// Solves; false if the system is empty or not positive definite even with the ridge.
  bool solve(std::vector<double>& x) const;
  /// Diagonal of the inverse of A^T W A (parameter variances up to the residual scale).
  bool inverseDiagonal(std::vector<double>& d) const;
  int size() const { return n_; }

 private:
  int n_;
  std::vector<double> a_;
  std::vector<double> b_;
};

/// Cholesky factorisation in place of a symmetric positive definite n x n matrix (row major,
/// lower triangle). Returns false if not positive definite.
bool choleskyFactor(std::vector<double>& a, int n);
void choleskySolve(const std::vector<double>& l, int n, std::vector<double>& x);

}  // namespace rwtacho::numeric
