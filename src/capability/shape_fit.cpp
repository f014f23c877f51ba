#include "graspmap/capability/shape_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "graspmap/core/error.hpp"

namespace graspmap {

const char* shape_name(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::empty:
      return "empty";
    case ShapeKind::sphere:
      return "sphere";
    case ShapeKind::cone:
      return "cone";
    case ShapeKind::cylinder:
      return "cylinder";
    case ShapeKind::band:
      return "band";
  }
  return "unknown";
}

bool Shape::contains(const Eigen::Vector3d& direction) const {
  const double cosine = std::clamp(direction.dot(axis), -1.0, 1.0);
  const double theta = std::acos(cosine);
  switch (kind) {
    case ShapeKind::empty:
      return false;
    case ShapeKind::sphere:
      return true;
    case ShapeKind::cone:
      return theta <= angle;
    case ShapeKind::cylinder:
      return std::min(theta, std::numbers::pi - theta) <= angle;
    case ShapeKind::band:
      return std::abs(std::numbers::pi / 2 - theta) <= angle;
  }
  return false;
}

namespace {

void check_sizes(std::span<const Eigen::Vector3d> directions,
                 std::span<const std::uint8_t> reachable) {
  if (directions.size() != reachable.size())
    throw InputError("shape fit: " + std::to_string(directions.size()) + " directions but " +
                     std::to_string(reachable.size()) + " reachability flags");
}

std::size_t count_reachable(std::span<const std::uint8_t> reachable) {
  return static_cast<std::size_t>(
      std::count_if(reachable.begin(), reachable.end(), [](std::uint8_t r) { return r != 0; }));
}

/// A monotone key of the shape's angle measure (inside iff key <= threshold), cheap to compute.
double measure_key(ShapeKind kind, double cosine) {
  switch (kind) {
    case ShapeKind::cone:
      return -cosine;  // angle = acos(cosine)
    case ShapeKind::cylinder:
      return -std::abs(cosine);  // angle = acos(|cosine|)
    default:
      return std::abs(cosine);  // band: angle = asin(|cosine|)
  }
}

double key_to_angle(ShapeKind kind, double key) {
  key = std::clamp(key, -1.0, 1.0);
  return kind == ShapeKind::band ? std::asin(key) : std::acos(-key);
}

}  // namespace

double shape_fit_error(const Shape& shape, std::span<const Eigen::Vector3d> directions,
                       std::span<const std::uint8_t> reachable) {
  check_sizes(directions, reachable);
  std::size_t reached = 0;
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const bool is_reachable = reachable[i] != 0;
    reached += is_reachable;
    wrong += is_reachable != shape.contains(directions[i]);
  }
  return reached == 0 ? 0.0 : 100.0 * static_cast<double>(wrong) / static_cast<double>(reached);
}

ShapeFit fit_about_axis(ShapeKind kind, const Eigen::Vector3d& axis,
                        std::span<const Eigen::Vector3d> directions,
                        std::span<const std::uint8_t> reachable) {
  check_sizes(directions, reachable);
  if (kind != ShapeKind::cone && kind != ShapeKind::cylinder && kind != ShapeKind::band)
    throw InputError(std::string("fit_about_axis: no opening angle to fit for ") +
                     shape_name(kind));
  const Eigen::Vector3d unit_axis = axis.normalized();
  const std::size_t n = directions.size();
  const std::size_t reached = count_reachable(reachable);
  ShapeFit best{Shape{kind, unit_axis, 0.0}, 0.0};
  if (reached == 0) return best;

  std::vector<std::pair<double, bool>> keyed(n);
  for (std::size_t i = 0; i < n; ++i)
    keyed[i] = {measure_key(kind, directions[i].dot(unit_axis)), reachable[i] != 0};
  std::sort(keyed.begin(), keyed.end());

  // After taking the first k directions inside: errors = reachable outside + unreachable inside.
  // k = 0 (an angle below every direction's: nothing inside, SFE 100) is the starting best.
  std::size_t reachable_outside = reached;
  std::size_t unreachable_inside = 0;
  std::size_t best_errors = reached;
  best.shape.angle = 0.5 * std::max(0.0, key_to_angle(kind, keyed[0].first));
  for (std::size_t k = 1; k <= n; ++k) {
    if (keyed[k - 1].second)
      --reachable_outside;
    else
      ++unreachable_inside;
    if (k < n && keyed[k].first <= keyed[k - 1].first) continue;  // cannot split a tie
    const std::size_t errors = reachable_outside + unreachable_inside;
    if (errors < best_errors) {
      best_errors = errors;
      const double inside_angle = key_to_angle(kind, keyed[k - 1].first);
      const double max_angle = kind == ShapeKind::cone ? std::numbers::pi : std::numbers::pi / 2;
      const double outside_angle = k < n ? key_to_angle(kind, keyed[k].first) : max_angle;
      best.shape.angle = 0.5 * (inside_angle + outside_angle);
    }
  }
  best.sfe = 100.0 * static_cast<double>(best_errors) / static_cast<double>(reached);
  return best;
}

std::vector<Eigen::Vector3d> candidate_axes(std::span<const Eigen::Vector3d> directions,
                                            std::span<const std::uint8_t> reachable) {
  check_sizes(directions, reachable);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  std::size_t reached = 0;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    if (!reachable[i]) continue;
    sum += directions[i];
    moment += directions[i] * directions[i].transpose();
    ++reached;
  }
  std::vector<Eigen::Vector3d> axes;
  if (reached == 0) return axes;
  auto add = [&](const Eigen::Vector3d& axis) {
    if (!(axis.norm() > 1e-9)) return;
    axes.push_back(axis.normalized());
    axes.push_back(-axes.back());
  };
  add(sum);
  const double count = static_cast<double>(reached);
  const Eigen::Vector3d mean = sum / count;
  const Eigen::Matrix3d covariance = moment / count - mean * mean.transpose();
  for (const Eigen::Matrix3d& matrix : {Eigen::Matrix3d(moment / count), covariance}) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(matrix);
    for (int c = 0; c < 3; ++c) add(eigen.eigenvectors().col(c));
  }
  return axes;
}

namespace {

/// Local search for a better axis: tilts the axis by +-step about two perpendicular axes, keeps a
/// strict improvement, halves the step when none helps.
ShapeFit refine_axis(ShapeFit fit, std::span<const Eigen::Vector3d> directions,
                     std::span<const std::uint8_t> reachable) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  for (double step = 8.0 * kDegree; step >= 0.25 * kDegree && fit.sfe > 0.0;) {
    const Eigen::Vector3d& axis = fit.shape.axis;
    const Eigen::Vector3d helper =
        std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = axis.cross(helper).normalized();
    const Eigen::Vector3d v = axis.cross(u);
    bool improved = false;
    for (const Eigen::Vector3d& tilt : {u, Eigen::Vector3d(-u), v, Eigen::Vector3d(-v)}) {
      const Eigen::Vector3d candidate = Eigen::AngleAxisd(step, tilt) * axis;
      const ShapeFit trial = fit_about_axis(fit.shape.kind, candidate, directions, reachable);
      if (trial.sfe < fit.sfe) {
        fit = trial;
        improved = true;
        break;
      }
    }
    if (!improved) step *= 0.5;
  }
  return fit;
}

}  // namespace

/// Kinds whose best candidate axis is more than this (in SFE points) behind the best kind are not
/// refined. On the default arm at 10 cm this leaves the map unchanged (same mean SFE, same eval
/// answers on 1M frames) and fits 2.4 times faster than refining every kind.
constexpr double kRefineMargin = 10.0;

ShapeFit fit_shape(std::span<const Eigen::Vector3d> directions,
                   std::span<const std::uint8_t> reachable) {
  check_sizes(directions, reachable);
  const std::size_t reached = count_reachable(reachable);
  if (reached == 0) return {Shape{ShapeKind::empty}, 0.0};
  ShapeFit best{Shape{ShapeKind::sphere}, 100.0 * static_cast<double>(directions.size() - reached) /
                                              static_cast<double>(reached)};
  if (reached == directions.size()) return best;

  const std::vector<Eigen::Vector3d> axes = candidate_axes(directions, reachable);
  std::array<ShapeFit, 3> of_kind;
  const std::array<ShapeKind, 3> kinds = {ShapeKind::cone, ShapeKind::cylinder, ShapeKind::band};
  double least = 1e300;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    of_kind[k] = ShapeFit{Shape{kinds[k]}, 1e300};
    // Axes come in +- pairs; only the cone tells the two signs apart.
    const std::size_t stride = kinds[k] == ShapeKind::cone ? 1 : 2;
    for (std::size_t a = 0; a < axes.size(); a += stride) {
      const ShapeFit fit = fit_about_axis(kinds[k], axes[a], directions, reachable);
      if (fit.sfe < of_kind[k].sfe) of_kind[k] = fit;
    }
    least = std::min(least, of_kind[k].sfe);
  }
  // The local search costs most of the time; it is spent only on kinds that start close to the
  // best (it lowers SFE by a few points, not by tens).
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (of_kind[k].sfe > least + kRefineMargin) continue;
    const ShapeFit refined = refine_axis(of_kind[k], directions, reachable);
    if (refined.sfe < best.sfe) best = refined;
  }
  return best;
}

}  // namespace graspmap
