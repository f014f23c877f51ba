#include "graspmap/mesh/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "face_bvh.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/mesh/surface_locator.hpp"

namespace graspmap {

void DistanceFieldOptions::validate() const {
  if (!(std::isfinite(spacing) && spacing > 0.0))
    throw InputError("distance field: spacing must be > 0");
  if (!(std::isfinite(band) && band > 0.0)) throw InputError("distance field: band must be > 0");
  if (max_nodes < 8) throw InputError("distance field: max_nodes must be at least 8");
}

namespace {

/// Offsets of the parity rays from the node columns, as fractions of the spacing: generic
/// values, so that rays of regular (built-in) meshes do not run exactly through their edges.
constexpr double kRayOffsetX = 1.37e-4;
constexpr double kRayOffsetY = 2.91e-4;

/// z of the points where the vertical ray through (x, y) crosses the mesh, per column.
std::vector<std::vector<double>> column_crossings(const TriangleMesh& mesh,
                                                  const Eigen::Vector3d& origin, double spacing,
                                                  const std::size_t dims[3]) {
  std::vector<std::vector<double>> crossings(dims[0] * dims[1]);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d& a = mesh.corner(f, 0);
    const Eigen::Vector3d& b = mesh.corner(f, 1);
    const Eigen::Vector3d& c = mesh.corner(f, 2);
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area == 0.0) continue;  // vertical: no ray crosses it at a single point
    auto column_range = [&](int k, std::size_t& lo, std::size_t& hi) {
      const double low = std::min({a[k], b[k], c[k]});
      const double high = std::max({a[k], b[k], c[k]});
      const double offset = (k == 0 ? kRayOffsetX : kRayOffsetY);
      const double first = std::ceil((low - origin[k]) / spacing - offset);
      const double last = std::floor((high - origin[k]) / spacing - offset);
      if (last < 0.0 || first > static_cast<double>(dims[k] - 1)) return false;
      lo = static_cast<std::size_t>(std::max(first, 0.0));
      hi = static_cast<std::size_t>(std::min(last, static_cast<double>(dims[k] - 1)));
      return lo <= hi;
    };
    std::size_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    if (!column_range(0, x0, x1) || !column_range(1, y0, y1)) continue;
    for (std::size_t y = y0; y <= y1; ++y)
      for (std::size_t x = x0; x <= x1; ++x) {
        const double px = origin.x() + (static_cast<double>(x) + kRayOffsetX) * spacing;
        const double py = origin.y() + (static_cast<double>(y) + kRayOffsetY) * spacing;
        // Barycentric coordinates of (px, py) in the triangle's projection.
        const double u = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / area;
        const double v = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / area;
        const double w = 1.0 - u - v;
        if (u < 0.0 || v < 0.0 || w < 0.0) continue;
        crossings[y * dims[0] + x].push_back(u * a.z() + v * b.z() + w * c.z());
      }
  }
  for (auto& column : crossings) std::sort(column.begin(), column.end());
  return crossings;
}

/// Unsigned distances to the surface at the grid nodes, clamped to `band`: one bounded nearest-face
/// query per node in a bounding-volume hierarchy of the faces, O(nodes x log faces). The former
/// build went face by face over each face's box grown by the band (faces x band volume: 12 s at
/// 327,680 faces). Both take the minimum of the same exact point-triangle distances, so the
/// values are the same (the tests compare them node by node). Slabs of z run in parallel, each
/// node on its own, so the result does not depend on the thread count.
std::vector<float> nearest_face_distances(const detail::FaceBvh& bvh, const Eigen::Vector3d& origin,
                                          double spacing, const std::size_t dims[3], double band) {
  std::vector<float> values(dims[0] * dims[1] * dims[2]);
  const int threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  parallel_for(dims[2], threads, [&](std::size_t z, std::size_t) {
    for (std::size_t y = 0; y < dims[1]; ++y)
      for (std::size_t x = 0; x < dims[0]; ++x) {
        const Eigen::Vector3d p =
            origin + spacing * Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y),
                                               static_cast<double>(z));
        values[(z * dims[1] + y) * dims[0] + x] =
            std::min(static_cast<float>(band), static_cast<float>(bvh.distance_below(p, band)));
      }
  });
  return values;
}

}  // namespace

SignedDistanceField::SignedDistanceField(const TriangleMesh& mesh, DistanceFieldOptions options) {
  build(mesh, detail::FaceBvh(mesh), options);
}

SignedDistanceField::SignedDistanceField(const SurfaceLocator& locator,
                                         DistanceFieldOptions options) {
  build(locator.mesh(), *locator.hierarchy_, options);
}

void SignedDistanceField::build(const TriangleMesh& mesh, const detail::FaceBvh& hierarchy,
                                DistanceFieldOptions options) {
  options.validate();
  if (mesh.num_faces() == 0) throw InputError("distance field: the mesh has no faces");
  band_ = options.band;
  signed_ = mesh.closed() && mesh.consistently_oriented();
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(band_);
  origin_ = mesh.bounds().min() - grow;
  const Eigen::Vector3d size = mesh.bounds().sizes() + 2.0 * grow;
  spacing_ = options.spacing;
  for (;;) {
    std::size_t nodes = 1;
    for (int k = 0; k < 3; ++k) {
      dims_[k] = static_cast<std::size_t>(std::ceil(size[k] / spacing_)) + 1;
      nodes *= dims_[k];
    }
    if (nodes <= options.max_nodes) break;
    spacing_ *= 1.1;
  }
  bounds_ = Eigen::AlignedBox3d(
      origin_, origin_ + spacing_ * Eigen::Vector3d(static_cast<double>(dims_[0] - 1),
                                                    static_cast<double>(dims_[1] - 1),
                                                    static_cast<double>(dims_[2] - 1)));

  std::vector<std::vector<double>> crossings;
  if (signed_) crossings = column_crossings(mesh, origin_, spacing_, dims_);
  values_ = nearest_face_distances(hierarchy, origin_, spacing_, dims_, band_);
  if (signed_) {
    for (std::size_t z = 0; z < dims_[2]; ++z)
      for (std::size_t y = 0; y < dims_[1]; ++y)
        for (std::size_t x = 0; x < dims_[0]; ++x) {
          const auto& column = crossings[y * dims_[0] + x];
          const double height = origin_.z() + spacing_ * static_cast<double>(z);
          const auto below =
              std::lower_bound(column.begin(), column.end(), height) - column.begin();
          if (below % 2 == 1) values_[node(x, y, z)] = -values_[node(x, y, z)];
        }
  }
}

double SignedDistanceField::distance(const Eigen::Vector3d& p) const {
  Eigen::Vector3d unused;
  return distance(p, unused);
}

double SignedDistanceField::distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const {
  gradient.setZero();
  const Eigen::Vector3d u = (p - origin_) / spacing_;
  std::size_t i[3];
  double t[3];
  for (int k = 0; k < 3; ++k) {
    // Negated comparison: NaN coordinates land here too.
    if (!(u[k] >= 0.0 && u[k] < static_cast<double>(dims_[k] - 1))) return band_;
    const double cell = std::floor(u[k]);
    i[k] = static_cast<std::size_t>(cell);
    t[k] = u[k] - cell;
  }
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        c[dz][dy][dx] =
            values_[node(i[0] + static_cast<std::size_t>(dx), i[1] + static_cast<std::size_t>(dy),
                         i[2] + static_cast<std::size_t>(dz))];
  // Interpolate along x, then y, then z, keeping the partial derivatives.
  double cx[2][2], dcx[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) {
      cx[dz][dy] = c[dz][dy][0] + t[0] * (c[dz][dy][1] - c[dz][dy][0]);
      dcx[dz][dy] = c[dz][dy][1] - c[dz][dy][0];
    }
  double cy[2], dcy_x[2], dcy_y[2];
  for (int dz = 0; dz < 2; ++dz) {
    cy[dz] = cx[dz][0] + t[1] * (cx[dz][1] - cx[dz][0]);
    dcy_x[dz] = dcx[dz][0] + t[1] * (dcx[dz][1] - dcx[dz][0]);
    dcy_y[dz] = cx[dz][1] - cx[dz][0];
  }
  const double value = cy[0] + t[2] * (cy[1] - cy[0]);
  gradient.x() = (dcy_x[0] + t[2] * (dcy_x[1] - dcy_x[0])) / spacing_;
  gradient.y() = (dcy_y[0] + t[2] * (dcy_y[1] - dcy_y[0])) / spacing_;
  gradient.z() = (cy[1] - cy[0]) / spacing_;
  return value;
}

}  // namespace graspmap
