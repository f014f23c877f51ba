#include "graspmap/core/random.hpp"

#include <cmath>

namespace graspmap {

double Rng::normal() {
  // Marsaglia's polar method: exact in distribution and uses only uniform() and log/sqrt.
  while (true) {
    const double u = 2.0 * uniform() - 1.0;
    const double v = 2.0 * uniform() - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

}  // namespace graspmap
