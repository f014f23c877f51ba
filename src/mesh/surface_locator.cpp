#include "graspmap/mesh/surface_locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "face_bvh.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi regions of the vertices, edges and the face, in that order.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

namespace {
/// Shells of grid cells searched around a query's home cell before the face hierarchy takes
/// over: near-surface queries end within them; beyond, the shells' cells grow as the cube.
constexpr std::int64_t kGridRings = 2;
}  // namespace

SurfaceLocator::SurfaceLocator(const TriangleMesh& mesh)
    : mesh_(&mesh), hierarchy_(std::make_shared<const detail::FaceBvh>(mesh)) {
  const Eigen::AlignedBox3d& box = mesh.bounds();
  // Cell edge sqrt(2 * mean face area), two mean faces' worth of surface per cell crossed
  // flat. The planner's queries (the robustness test's) lie within a fraction of a millimetre
  // of the surface and mostly end in their home cell, so small cells pay: bench_mesh measured
  // 1.8 times faster near-surface queries than with twice this edge, 1.2 times slower queries
  // far from the surface (docs/BENCHMARKS.md). The grid never exceeds 256 cells a side.
  const double mean_area = mesh.total_area() / static_cast<double>(mesh.num_faces());
  const double extent = box.sizes().maxCoeff();
  cell_ = std::max(std::sqrt(2.0 * mean_area), extent / 256.0);
  if (!(cell_ > 0.0)) cell_ = 1.0;
  origin_ = box.min();
  for (int k = 0; k < 3; ++k)
    dims_[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(box.sizes()[k] / cell_) + 1);

  auto cell_range = [&](std::size_t f, int k, std::int64_t& lo, std::int64_t& hi) {
    double a = mesh.corner(f, 0)[k], b = a;
    for (int c = 1; c < 3; ++c) {
      a = std::min(a, mesh.corner(f, c)[k]);
      b = std::max(b, mesh.corner(f, c)[k]);
    }
    lo = std::clamp<std::int64_t>(static_cast<std::int64_t>((a - origin_[k]) / cell_), 0,
                                  dims_[k] - 1);
    hi = std::clamp<std::int64_t>(static_cast<std::int64_t>((b - origin_[k]) / cell_), 0,
                                  dims_[k] - 1);
  };
  const auto cells = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  std::vector<std::uint32_t> counts(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      std::int64_t lo[3], hi[3];
      for (int k = 0; k < 3; ++k) cell_range(f, k, lo[k], hi[k]);
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const auto i = static_cast<std::size_t>(cell_index(x, y, z));
            if (pass == 0)
              ++counts[i + 1];
            else
              cell_faces_[counts[i]++] = static_cast<std::uint32_t>(f);
          }
    }
    if (pass == 0) {
      for (std::size_t i = 0; i < cells; ++i) counts[i + 1] += counts[i];
      cell_start_ = counts;
      cell_faces_.resize(counts[cells]);
    }
  }
}

std::optional<SurfacePoint> SurfaceLocator::search(const Eigen::Vector3d& p, double radius) const {
  const TriangleMesh& mesh = *mesh_;
  SurfacePoint best;
  best.face = std::numeric_limits<std::size_t>::max();
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](std::size_t f) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
    const double d = (q - p).norm();
    if (d < best.distance || (d == best.distance && f < best.face)) best = {q, f, d};
  };
  // Distance from p to the grid's box: points far outside scan every face once instead.
  const Eigen::Vector3d grid_max = origin_ + cell_ * Eigen::Vector3d(static_cast<double>(dims_[0]),
                                                                     static_cast<double>(dims_[1]),
                                                                     static_cast<double>(dims_[2]));
  const Eigen::Vector3d outside = (origin_ - p).cwiseMax(p - grid_max).cwiseMax(0.0);
  if (outside.norm() > radius) return std::nullopt;
  // The hierarchy finishes a search the grid did not settle: its answer is the nearest face
  // over the whole mesh, ties to the lower index, as the grid's would have been.
  const auto finish_in_hierarchy = [&] {
    if (best.distance > radius) {
      best.distance = radius;
      best.face = std::numeric_limits<std::size_t>::max();
    }
    hierarchy_->nearest(p, best);
  };
  if (outside.norm() > 4.0 * cell_) {
    finish_in_hierarchy();
  } else {
    std::int64_t home[3];
    for (int k = 0; k < 3; ++k)
      home[k] = std::clamp<std::int64_t>(
          static_cast<std::int64_t>(std::floor((p[k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
    const std::int64_t max_ring = std::max({dims_[0], dims_[1], dims_[2]});
    for (std::int64_t ring = 0; ring <= max_ring; ++ring) {
      // Every cell of this ring and beyond lies outside the cube of the rings inside it, so the
      // distance from p to that cube's boundary bounds their faces' distance (0 when p lies
      // outside the cube, as it can outside the grid). Near-surface queries, the robustness
      // test's, mostly stop after the home cell.
      double lower_bound = std::numeric_limits<double>::infinity();
      if (ring == 0) lower_bound = 0.0;
      for (int k = 0; k < 3 && ring > 0; ++k) {
        const double low = origin_[k] + static_cast<double>(home[k] - (ring - 1)) * cell_;
        const double high = origin_[k] + static_cast<double>(home[k] + ring) * cell_;
        lower_bound = std::min({lower_bound, p[k] - low, high - p[k]});
      }
      lower_bound = std::max(0.0, lower_bound);
      if (lower_bound > best.distance || lower_bound > radius) break;
      if (ring > kGridRings) {
        finish_in_hierarchy();
        break;
      }
      for (std::int64_t z = home[2] - ring; z <= home[2] + ring; ++z) {
        if (z < 0 || z >= dims_[2]) continue;
        for (std::int64_t y = home[1] - ring; y <= home[1] + ring; ++y) {
          if (y < 0 || y >= dims_[1]) continue;
          for (std::int64_t x = home[0] - ring; x <= home[0] + ring; ++x) {
            if (x < 0 || x >= dims_[0]) continue;
            const bool on_shell = std::abs(x - home[0]) == ring || std::abs(y - home[1]) == ring ||
                                  std::abs(z - home[2]) == ring;
            if (!on_shell) continue;
            // A face nearer than the best (or as near, for the tie rule) has its nearest point
            // to p in a cell it is listed in (the point lies in the face's box): a cell further
            // from p than the best face cannot hold one. The margins (relative as the
            // hierarchy's, and a billionth of a cell) cover the rounding of the cells' bounds
            // and of the faces' cell ranges.
            if (ring > 0) {
              const Eigen::Vector3d low =
                  origin_ + cell_ * Eigen::Vector3d(static_cast<double>(x), static_cast<double>(y),
                                                    static_cast<double>(z));
              const Eigen::Vector3d gap =
                  (low - p).cwiseMax(p - (low.array() + cell_).matrix()).cwiseMax(0.0);
              const double bound = best.distance * (1.0 + 1e-9) + 1e-9 * cell_;
              if (gap.squaredNorm() > bound * bound) continue;
            }
            const auto i = static_cast<std::size_t>(cell_index(x, y, z));
            for (std::uint32_t k = cell_start_[i]; k < cell_start_[i + 1]; ++k)
              consider(cell_faces_[k]);
          }
        }
      }
    }
  }
  if (best.distance > radius || best.face == std::numeric_limits<std::size_t>::max())
    return std::nullopt;
  return best;
}

bool SurfaceLocator::any_face_within(const Eigen::Vector3d& p, double radius) const {
  return hierarchy_->any_below(p, radius);
}

void SurfaceLocator::faces_overlapping(const Eigen::AlignedBox3d& box,
                                       std::vector<std::uint32_t>& faces) const {
  find_face_overlapping(box, [&](std::uint32_t face) {
    faces.push_back(face);
    return false;
  });
}

bool SurfaceLocator::visit_overlapping(const Eigen::AlignedBox3d& box, const OrientedBox* oriented,
                                       std::span<const Ball> near, const Ball* skip,
                                       bool (*visit)(void*, std::uint32_t), void* context) const {
  return hierarchy_->visit_overlapping(box.min(), box.max(), oriented, near.data(), near.size(),
                                       skip, visit, context);
}

bool SurfaceLocator::visit_pairs(const FaceHierarchy& other, const Eigen::Matrix3d& R,
                                 const Eigen::Vector3d& T, double margin, const Ball* skip,
                                 bool (*visit)(void*, std::uint32_t, std::uint32_t),
                                 void* context) const {
  return hierarchy_->visit_pairs(*other.hierarchy_, R, T, margin, skip, visit, context);
}

FaceHierarchy::FaceHierarchy(std::shared_ptr<const TriangleMesh> mesh, std::uint32_t leaf_faces)
    : mesh_(std::move(mesh)) {
  if (!mesh_) throw InputError("face hierarchy: no mesh");
  hierarchy_ = std::make_shared<const detail::FaceBvh>(*mesh_, leaf_faces);
}

FaceHierarchy::~FaceHierarchy() = default;

SurfacePoint SurfaceLocator::closest(const Eigen::Vector3d& p) const {
  return *search(p, std::numeric_limits<double>::infinity());
}

std::optional<SurfacePoint> SurfaceLocator::closest_within(const Eigen::Vector3d& p,
                                                           double radius) const {
  return search(p, radius);
}

}  // namespace graspmap
