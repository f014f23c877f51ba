#include "face_bvh.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <utility>

#include "graspmap/core/depth_first.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/surface_locator.hpp"

namespace graspmap::detail {

namespace {

double box_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& low,
                            const Eigen::Vector3d& high) {
  return (low - p).cwiseMax(p - high).cwiseMax(0.0).squaredNorm();
}

}  // namespace

FaceBvh::FaceBvh(const TriangleMesh& mesh, std::uint32_t leaf_faces)
    : mesh_(&mesh), leaf_faces_(std::max<std::uint32_t>(leaf_faces, 1)) {
  const std::size_t n = mesh.num_faces();
  // The hierarchy indexes faces and nodes (up to twice the faces) with 32 bits: half the
  // memory of its hot loops, and 2^31 faces are some 100 GB of mesh.
  constexpr std::size_t kMaxFaces = std::numeric_limits<std::uint32_t>::max() / 2;
  if (n > kMaxFaces)
    throw InputError("a mesh of " + std::to_string(n) + " faces is more than the " +
                     std::to_string(kMaxFaces) + " a face hierarchy can index");
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<Eigen::Vector3d> centroids(n);
  for (std::size_t f = 0; f < n; ++f) centroids[f] = mesh.face_centroid(f);
  nodes_.reserve(2 * (n / leaf_faces_ + 1));
  if (n > 0) build(0, static_cast<std::uint32_t>(n), centroids);
}

std::uint32_t FaceBvh::build(std::uint32_t first, std::uint32_t last,
                             const std::vector<Eigen::Vector3d>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  Eigen::Vector3d centre_low = low, centre_high = high;
  for (std::uint32_t k = first; k < last; ++k) {
    const std::uint32_t f = order_[k];
    for (int c = 0; c < 3; ++c) {
      low = low.cwiseMin(mesh_->corner(f, c));
      high = high.cwiseMax(mesh_->corner(f, c));
    }
    centre_low = centre_low.cwiseMin(centroids[f]);
    centre_high = centre_high.cwiseMax(centroids[f]);
  }
  nodes_[index].low = low;
  nodes_[index].high = high;
  if (last - first <= leaf_faces_) {
    nodes_[index].first = first;
    nodes_[index].count = last - first;
    return index;
  }
  int axis = 0;
  (centre_high - centre_low).maxCoeff(&axis);
  const std::uint32_t middle = first + (last - first) / 2;
  std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + last,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return centroids[a][axis] < centroids[b][axis] ||
                            (centroids[a][axis] == centroids[b][axis] && a < b);
                   });
  build(first, middle, centroids);
  const std::uint32_t right = build(middle, last, centroids);
  nodes_[index].first = right;
  return index;
}

double FaceBvh::distance_below(const Eigen::Vector3d& p, double radius) const {
  SurfacePoint best;
  best.face = std::numeric_limits<std::size_t>::max();
  best.distance = radius;
  nearest(p, best);
  return best.distance;
}

void FaceBvh::nearest(const Eigen::Vector3d& p, SurfacePoint& best) const {
  double best_squared = best.distance * best.distance;
  const auto to_box = [&](const Node& node) {
    return box_distance_squared(p, node.low, node.high);
  };
  visit_depth_first(
      std::span(nodes_), is_leaf, right_child,
      // Rounding could make a box's computed distance exceed that of a face inside it by an
      // ulp: the margin keeps every box that may hold a nearer face (or one as near, for the
      // ties).
      [&](const Node& node) { return !(to_box(node) > best_squared * (1.0 + 1e-9)); },
      [&](const Node& node) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
          const std::uint32_t f = order_[k];
          const Eigen::Vector3d q = closest_point_on_triangle(
              p, mesh_->corner(f, 0), mesh_->corner(f, 1), mesh_->corner(f, 2));
          const double d = (q - p).norm();
          if (d < best.distance || (d == best.distance && f < best.face)) {
            best = {q, f, d};
            best_squared = d * d;
          }
        }
      },
      // The nearer child first (the left one when as near).
      [&](const Node& left, const Node& right) { return to_box(left) <= to_box(right); });
}

bool FaceBvh::any_below(const Eigen::Vector3d& p, double radius) const {
  if (!(radius > 0.0)) return false;
  // The margin as in nearest: rounding must not drop a box that holds a face below the radius.
  const double bound_squared = radius * radius * (1.0 + 1e-9);
  return visit_depth_first(
      std::span(nodes_), is_leaf, right_child,
      [&](const Node& node) {
        return !(box_distance_squared(p, node.low, node.high) > bound_squared);
      },
      [&](const Node& node) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
          const std::uint32_t f = order_[k];
          const Eigen::Vector3d q = closest_point_on_triangle(
              p, mesh_->corner(f, 0), mesh_->corner(f, 1), mesh_->corner(f, 2));
          if ((q - p).norm() < radius) return true;
        }
        return false;
      });
}

bool FaceBvh::visit_overlapping(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                                const OrientedBox* oriented, const Ball* near,
                                std::size_t near_count, const Ball* skip,
                                bool (*visit)(void* context, std::uint32_t face),
                                void* context) const {
  const auto apart = [&](const Eigen::Vector3d& box_low, const Eigen::Vector3d& box_high) {
    return (box_low.array() > high.array()).any() || (box_high.array() < low.array()).any();
  };
  // Along the oriented box's own axes: a node's box projected onto them, a face's corners
  // taken into its frame (far tighter than the world box for a slanted box).
  const auto apart_oriented = [&](const Eigen::Vector3d& box_low, const Eigen::Vector3d& box_high) {
    const Eigen::Vector3d offset =
        oriented->axes.transpose() * (0.5 * (box_low + box_high) - oriented->center);
    const Eigen::Vector3d reach =
        oriented->half + oriented->axes.transpose().cwiseAbs() * (0.5 * (box_high - box_low));
    return (offset.cwiseAbs().array() > reach.array()).any();
  };
  const auto face_apart_oriented = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
    const Eigen::Vector3d la = oriented->axes.transpose() * (a - oriented->center);
    const Eigen::Vector3d lb = oriented->axes.transpose() * (b - oriented->center);
    const Eigen::Vector3d lc = oriented->axes.transpose() * (c - oriented->center);
    return (la.cwiseMin(lb).cwiseMin(lc).array() > oriented->half.array()).any() ||
           (la.cwiseMax(lb).cwiseMax(lc).array() < -oriented->half.array()).any();
  };
  // A box beyond `near`: the distance from each ball's centre to the box exceeds its radius.
  if (!near) near_count = 0;
  const auto beyond_near = [&](const Eigen::Vector3d& box_low, const Eigen::Vector3d& box_high) {
    for (std::size_t k = 0; k < near_count; ++k)
      if (box_distance_squared(near[k].center, box_low, box_high) <=
          near[k].radius * near[k].radius)
        return false;
    return true;
  };
  const double skip_squared = skip ? skip->radius * skip->radius : 0.0;
  const auto inside_skip = [&](const Eigen::Vector3d& p) {
    return (p - skip->center).squaredNorm() <= skip_squared;
  };
  // A box lies inside the ball when its corner farthest from the centre does.
  const auto box_inside_skip = [&](const Eigen::Vector3d& box_low,
                                   const Eigen::Vector3d& box_high) {
    return (box_low - skip->center)
               .cwiseAbs()
               .cwiseMax((box_high - skip->center).cwiseAbs())
               .squaredNorm() <= skip_squared;
  };
  return visit_depth_first(
      std::span(nodes_), is_leaf, right_child,
      [&](const Node& node) {
        if (apart(node.low, node.high) || (oriented && apart_oriented(node.low, node.high)))
          return false;
        if (near_count > 0 && beyond_near(node.low, node.high)) return false;
        return !(skip && box_inside_skip(node.low, node.high));
      },
      [&](const Node& node) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
          const std::uint32_t f = order_[k];
          const Eigen::Vector3d& a = mesh_->corner(f, 0);
          const Eigen::Vector3d& b = mesh_->corner(f, 1);
          const Eigen::Vector3d& c = mesh_->corner(f, 2);
          const Eigen::Vector3d face_low = a.cwiseMin(b).cwiseMin(c);
          const Eigen::Vector3d face_high = a.cwiseMax(b).cwiseMax(c);
          if (apart(face_low, face_high)) continue;
          if (near_count > 0 && beyond_near(face_low, face_high)) continue;
          if (oriented && face_apart_oriented(a, b, c)) continue;
          if (skip && inside_skip(a) && inside_skip(b) && inside_skip(c)) continue;
          if (visit(context, f)) return true;
        }
        return false;
      });
}

bool FaceBvh::visit_pairs(const FaceBvh& other, const Eigen::Matrix3d& R, const Eigen::Vector3d& T,
                          double margin, const Ball* skip,
                          bool (*visit)(void* context, std::uint32_t face,
                                        std::uint32_t other_face),
                          void* context) const {
  if (nodes_.empty() || other.nodes_.empty()) return false;
  const Eigen::Matrix3d abs_R = R.cwiseAbs();
  // Two boxes, each in its own frame, are apart when one of the six face axes separates them
  // (other's three axes first, then this mesh's): the box-box axis test without the nine edge
  // axes, which would cost more than the few extra pairs they remove.
  const auto apart = [&](const Node& a, const Node& b) {
    const Eigen::Vector3d half_a = 0.5 * (a.high - a.low), half_b = 0.5 * (b.high - b.low);
    const Eigen::Vector3d d = R * (0.5 * (a.low + a.high)) + T - 0.5 * (b.low + b.high);
    if ((d.cwiseAbs() - half_b - abs_R * half_a).maxCoeff() > margin) return true;
    return ((R.transpose() * d).cwiseAbs() - half_a - abs_R.transpose() * half_b).maxCoeff() >
           margin;
  };
  const Eigen::Vector3d skip_center = skip ? skip->center : Eigen::Vector3d::Zero();
  const Eigen::Vector3d skip_center_other = R * skip_center + T;
  const double skip_squared = skip ? skip->radius * skip->radius : 0.0;
  const auto inside_skip = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& center) {
    return (p - center).squaredNorm() <= skip_squared;
  };
  // A box lies inside the ball when its corner farthest from the centre does (a rotation keeps
  // distances, so other's boxes are tested against the centre taken into other's frame).
  const auto box_inside_skip = [&](const Node& node, const Eigen::Vector3d& center) {
    return (node.low - center).cwiseAbs().cwiseMax((node.high - center).cwiseAbs()).squaredNorm() <=
           skip_squared;
  };
  const auto diagonal = [](const Node& node) { return (node.high - node.low).squaredNorm(); };
  // Depth-first over pairs: each split replaces one pair by two, so the stack never holds more
  // than the two depths together (each at most 33 for 2^32 faces) plus one.
  std::pair<std::uint32_t, std::uint32_t> stack[128];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const auto [ia, ib] = stack[--top];
    const Node& a = nodes_[ia];
    const Node& b = other.nodes_[ib];
    if (apart(a, b)) continue;
    if (skip && box_inside_skip(a, skip_center) && box_inside_skip(b, skip_center_other)) continue;
    const bool a_leaf = a.count > 0, b_leaf = b.count > 0;
    if (!a_leaf && (b_leaf || diagonal(a) >= diagonal(b))) {
      stack[top++] = {a.first, ib};  // right child
      stack[top++] = {ia + 1, ib};   // left child
      continue;
    }
    if (!b_leaf) {
      stack[top++] = {ia, b.first};
      stack[top++] = {ia, ib + 1};
      continue;
    }
    for (std::uint32_t k = a.first; k < a.first + a.count; ++k) {
      const std::uint32_t f = order_[k];
      const Eigen::Vector3d& fa = mesh_->corner(f, 0);
      const Eigen::Vector3d& fb = mesh_->corner(f, 1);
      const Eigen::Vector3d& fc = mesh_->corner(f, 2);
      // The face's box in other's frame, grown by the margin.
      const Eigen::Vector3d qa = R * fa + T, qb = R * fb + T, qc = R * fc + T;
      const Eigen::Vector3d low = qa.cwiseMin(qb).cwiseMin(qc).array() - margin;
      const Eigen::Vector3d high = qa.cwiseMax(qb).cwiseMax(qc).array() + margin;
      if ((low.array() > b.high.array()).any() || (high.array() < b.low.array()).any()) continue;
      const bool face_inside = skip && inside_skip(fa, skip_center) &&
                               inside_skip(fb, skip_center) && inside_skip(fc, skip_center);
      for (std::uint32_t m = b.first; m < b.first + b.count; ++m) {
        const std::uint32_t g = other.order_[m];
        const Eigen::Vector3d& ga = other.mesh_->corner(g, 0);
        const Eigen::Vector3d& gb = other.mesh_->corner(g, 1);
        const Eigen::Vector3d& gc = other.mesh_->corner(g, 2);
        if ((ga.cwiseMin(gb).cwiseMin(gc).array() > high.array()).any() ||
            (ga.cwiseMax(gb).cwiseMax(gc).array() < low.array()).any())
          continue;
        if (face_inside && inside_skip(ga, skip_center_other) &&
            inside_skip(gb, skip_center_other) && inside_skip(gc, skip_center_other))
          continue;
        if (visit(context, f, g)) return true;
      }
    }
  }
  return false;
}

}  // namespace graspmap::detail
