#include "rwtacho/numeric/linalg.hpp"

#include <cmath>

namespace rwtacho::numeric {

void NormalEquations::addSparse(const int* idx, const double* val, int nnz, double weight, double y) {
  for (int i = 0; i < nnz; ++i) {
    const auto r = static_cast<std::size_t>(idx[i]);
    const double wv = weight * val[i];
    b_[r] += wv * y;
    // the lower triangle only: the factorisation reads nothing else (the matrix is symmetric)
    for (int j = 0; j < nnz; ++j) {
      if (idx[j] <= idx[i]) {
        a_[r * static_cast<std::size_t>(n_) + static_cast<std::size_t>(idx[j])] += wv * val[j];
      }
    }
  }
}

void NormalEquations::addProximal(const std::vector<double>& x0, double weight) {
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a_[k * static_cast<std::size_t>(n_) + k] += weight;
    b_[k] += weight * (k < x0.size() ? x0[k] : 0.0);
  }
}

bool choleskyFactor(std::vector<double>& a, int n) {
  const auto N = static_cast<std::size_t>(n);
  for (std::size_t j = 0; j < N; ++j) {
    double d = a[j * N + j];
    for (std::size_t k = 0; k < j; ++k) {
      d -= a[j * N + k] * a[j * N + k];
    }
    if (!(d > 0.0)) {
      return false;
    }
    const double l = std::sqrt(d);
    a[j * N + j] = l;
    for (std::size_t i = j + 1; i < N; ++i) {
      double s = a[i * N + j];
      for (std::size_t k = 0; k < j; ++k) {
        s -= a[i * N + k] * a[j * N + k];
      }
      a[i * N + j] = s / l;
    }
  }
  return true;
}

void choleskySolve(const std::vector<double>& l, int n, std::vector<double>& x) {
  const auto N = static_cast<std::size_t>(n);
  for (std::size_t i = 0; i < N; ++i) {
    double s = x[i];
    for (std::size_t k = 0; k < i; ++k) {
      s -= l[i * N + k] * x[k];
    }
    x[i] = s / l[i * N + i];
  }
  for (std::size_t i = N; i-- > 0;) {
    double s = x[i];
    for (std::size_t k = i + 1; k < N; ++k) {
      s -= l[k * N + i] * x[k];
    }
    x[i] = s / l[i * N + i];
  }
}

namespace {
bool factorWithRidge(const std::vector<double>& a, int n, std::vector<double>& l) {
  const auto N = static_cast<std::size_t>(n);
  double trace = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    trace += a[i * N + i];
  }
  if (!(trace > 0.0)) {
    return false;
  }
  for (double ridge : {1e-12, 1e-9, 1e-6}) {
    l = a;
    for (std::size_t i = 0; i < N; ++i) {
      l[i * N + i] += ridge * trace / static_cast<double>(n);
    }
    if (choleskyFactor(l, n)) {
      return true;
    }
  }
  return false;
}
}  // namespace

bool NormalEquations::solve(std::vector<double>& x) const {
  if (n_ == 0) {
    x.clear();
    return true;
  }
  std::vector<double> l;
  if (!factorWithRidge(a_, n_, l)) {
    return false;
  }
  x = b_;
  choleskySolve(l, n_, x);
  return true;
}

bool NormalEquations::inverseDiagonal(std::vector<double>& d) const {
  std::vector<double> l;
  if (!factorWithRidge(a_, n_, l)) {
    return false;
  }
  d.assign(static_cast<std::size_t>(n_), 0.0);
  std::vector<double> e(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    std::fill(e.begin(), e.end(), 0.0);
    e[static_cast<std::size_t>(i)] = 1.0;
    choleskySolve(l, n_, e);
    d[static_cast<std::size_t>(i)] = e[static_cast<std::size_t>(i)];
  }
  return true;
}

}  // namespace rwtacho::numeric
