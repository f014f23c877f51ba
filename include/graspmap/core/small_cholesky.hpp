#pragma once

// Cholesky factorisation and solves for the tiny symmetric positive-definite systems of inner
// loops (the hand configurator's per-finger blocks, 3 to 8 unknowns). At these sizes Eigen's
// dynamic-size LLT runs through its blocked kernels and costs several times these plain loops;
// with the size known at compile time (Size > 0) the loops unroll.

#include <cmath>
#include <cstddef>

namespace graspmap {

/// Factors the leading n x n of `a` (n = Size, or a.rows() when Size is 0) as L L^T in place: L
/// in the lower triangle (the strict upper triangle is not touched), 1 / L(j, j) in
/// inverse_diagonal[j] (n entries). False when `a` is not positive definite (or has NaN).
template <int Size = 0, typename Matrix>
bool small_cholesky_factor(Matrix& a, double* inverse_diagonal) {
  const auto n = Size > 0 ? Size : static_cast<int>(a.rows());
  for (int j = 0; j < n; ++j) {
    double pivot = a(j, j);
    for (int k = 0; k < j; ++k) pivot -= a(j, k) * a(j, k);
    if (!(pivot > 0.0)) return false;
    const double inverse = 1.0 / std::sqrt(pivot);
    a(j, j) = 1.0 / inverse;
    inverse_diagonal[j] = inverse;
    for (int i = j + 1; i < n; ++i) {
      double sum = a(i, j);
      for (int k = 0; k < j; ++k) sum -= a(i, k) * a(j, k);
      a(i, j) = sum * inverse;
    }
  }
  return true;
}

/// Solves L L^T x = b in place (b becomes x) for every column of `b`, with L and its inverse
/// diagonal from small_cholesky_factor. Multiplies by the inverse diagonal: no divisions.
template <int Size = 0, typename Matrix, typename Rhs>
void small_cholesky_solve(const Matrix& l, const double* inverse_diagonal, Rhs&& b) {
  const auto n = Size > 0 ? Size : static_cast<int>(l.rows());
  for (int c = 0; c < static_cast<int>(b.cols()); ++c) {
    for (int i = 0; i < n; ++i) {  // L y = b
      double sum = b(i, c);
      for (int k = 0; k < i; ++k) sum -= l(i, k) * b(k, c);
      b(i, c) = sum * inverse_diagonal[i];
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = y
      double sum = b(i, c);
      for (int k = i + 1; k < n; ++k) sum -= l(k, i) * b(k, c);
      b(i, c) = sum * inverse_diagonal[i];
    }
  }
}

}  // namespace graspmap
