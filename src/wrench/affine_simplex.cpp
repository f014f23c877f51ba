#include "affine_simplex.hpp"

#include <cmath>

namespace graspmap::detail {

AffineSimplex greedy_affine_simplex(std::span<const Wrench> points,
                                    std::vector<Wrench>& residuals) {
  AffineSimplex simplex;
  const int n = static_cast<int>(points.size());
  if (n < 7) return simplex;  // flatness 0: fewer than 7 points never span 6-D

  Wrench centroid = Wrench::Zero();
  for (const Wrench& p : points) centroid += p;
  centroid /= n;
  int first = 0;
  double best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double d = (points[i] - centroid).squaredNorm();
    if (d > best) best = d, first = i;
  }
  simplex.indices[0] = first;

  // Residuals of p - v0 orthogonal to the directions chosen so far (modified Gram-Schmidt,
  // updated in place so each step costs O(n)).
  residuals.resize(n);
  for (int i = 0; i < n; ++i) residuals[i] = points[i] - points[first];
  for (int k = 1; k < 7; ++k) {
    int chosen = -1;
    double chosen_norm2 = -1.0;
    for (int i = 0; i < n; ++i) {
      const double r2 = residuals[i].squaredNorm();
      if (r2 > chosen_norm2) chosen_norm2 = r2, chosen = i;
    }
    simplex.indices[k] = chosen;
    const double norm = std::sqrt(chosen_norm2);
    if (k == 6) {
      simplex.flatness = norm;
      break;
    }
    if (norm == 0.0) {
      simplex.flatness = 0.0;
      break;
    }
    const Wrench q = residuals[chosen] / norm;
    for (int i = 0; i < n; ++i) residuals[i] -= q.dot(residuals[i]) * q;
  }
  return simplex;
}

}  // namespace graspmap::detail
