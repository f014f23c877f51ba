#include "graspmap/mesh/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "mesh_readers.hpp"

namespace graspmap {

void detail::check_mesh_arrays(const std::vector<Eigen::Vector3d>& vertices,
                               const std::vector<Face>& faces) {
  if (vertices.empty() || faces.empty()) throw InputError("the mesh is empty (no triangles)");
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite())
      throw InputError("vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  const auto n = static_cast<std::uint32_t>(vertices.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::uint32_t index : faces[f])
      if (index >= n)
        throw InputError("face " + std::to_string(f) + " refers to vertex " +
                         std::to_string(index) + " but the mesh has only " + std::to_string(n));
}

TriangleMesh::TriangleMesh(std::vector<Eigen::Vector3d> vertices, std::vector<Face> faces,
                           std::vector<std::uint16_t> face_parts,
                           std::vector<std::string> part_names)
    : vertices_(std::move(vertices)),
      faces_(std::move(faces)),
      face_parts_(std::move(face_parts)),
      part_names_(std::move(part_names)) {
  detail::check_mesh_arrays(vertices_, faces_);
  if (!face_parts_.empty()) {
    if (face_parts_.size() != faces_.size())
      throw InputError("part labels: " + std::to_string(face_parts_.size()) + " labels for " +
                       std::to_string(faces_.size()) + " faces");
    for (std::uint16_t part : face_parts_)
      if (part >= part_names_.size()) throw InputError("part label out of range");
  }
  compute_properties();
}

void TriangleMesh::compute_properties() {
  const std::size_t nf = faces_.size();
  normals_.resize(nf);
  areas_.resize(nf);
  bounds_.setEmpty();
  for (const auto& v : vertices_) bounds_.extend(v);

  // Signed volumes of the tetrahedra (origin shifted to the bounding-box centre for accuracy).
  const Eigen::Vector3d origin = bounds_.center();
  double volume6 = 0.0;
  Eigen::Vector3d volume_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  total_area_ = 0.0;
  for (std::size_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = corner(f, 0) - origin;
    const Eigen::Vector3d b = corner(f, 1) - origin;
    const Eigen::Vector3d c = corner(f, 2) - origin;
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double norm = cross.norm();
    areas_[f] = 0.5 * norm;
    normals_[f] = norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::Zero();
    total_area_ += areas_[f];
    area_moment += areas_[f] * (a + b + c) / 3.0;
    const double det = a.dot(b.cross(c));
    volume6 += det;
    volume_moment += det * (a + b + c) / 4.0;
  }
  volume_ = volume6 / 6.0;

  // Topology from the sorted directed edges (a hash map of 3 x faces entries cost 0.4 s and
  // ~50 bytes per edge at a million faces): a directed edge listed twice breaks the orientation,
  // and every edge must be used twice in all, in either direction.
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * nf);
  auto key = [](std::uint32_t i, std::uint32_t j) { return (std::uint64_t{i} << 32) | j; };
  for (const Face& face : faces_)
    for (int k = 0; k < 3; ++k) directed.push_back(key(face[k], face[(k + 1) % 3]));
  std::sort(directed.begin(), directed.end());
  closed_ = true;
  consistently_oriented_ = true;
  for (std::size_t first = 0; first < directed.size();) {
    std::size_t last = first + 1;
    while (last < directed.size() && directed[last] == directed[first]) ++last;
    const std::uint64_t edge = directed[first];
    const auto count = static_cast<std::ptrdiff_t>(last - first);
    const auto i = static_cast<std::uint32_t>(edge >> 32);
    const auto j = static_cast<std::uint32_t>(edge & 0xffffffffu);
    const auto reverse = std::equal_range(directed.begin(), directed.end(), key(j, i));
    const std::ptrdiff_t reverse_count = reverse.second - reverse.first;
    if (count + reverse_count != 2) closed_ = false;
    if (count > 1) consistently_oriented_ = false;
    first = last;
  }

  center_is_volume_centroid_ = closed_ && volume_ > 0.0;
  if (center_is_volume_centroid_)
    center_ = origin + volume_moment / volume6;
  else
    center_ = origin + (total_area_ > 0.0 ? Eigen::Vector3d(area_moment / total_area_)
                                          : Eigen::Vector3d::Zero());
  rho_ = 0.0;
  for (const auto& v : vertices_) rho_ = std::max(rho_, (v - center_).norm());
}

Eigen::Vector3d TriangleMesh::face_centroid(std::size_t f) const {
  return (corner(f, 0) + corner(f, 1) + corner(f, 2)) / 3.0;
}

int TriangleMesh::part_index(const std::string& name) const {
  const auto it = std::find(part_names_.begin(), part_names_.end(), name);
  return it == part_names_.end() ? -1 : static_cast<int>(it - part_names_.begin());
}

Eigen::Vector3d TriangleMesh::point_on_face(std::size_t f, double u, double v) const {
  // Square-root parametrisation: uniform in area over the triangle.
  const double su = std::sqrt(u);
  return (1.0 - su) * corner(f, 0) + su * (1.0 - v) * corner(f, 1) + su * v * corner(f, 2);
}

std::uint64_t TriangleMesh::content_hash() const {
  Fnv1a hash;
  const std::uint64_t counts[2] = {vertices_.size(), faces_.size()};
  hash.bytes(counts, sizeof counts);
  for (const auto& v : vertices_) {
    // +0.0 and -0.0 hash the same.
    const double xyz[3] = {v.x() + 0.0, v.y() + 0.0, v.z() + 0.0};
    hash.bytes(xyz, sizeof xyz);
  }
  for (const Face& face : faces_) hash.bytes(face.data(), sizeof(Face));
  return hash.value();
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3d& transform) const {
  if (transform.linear().determinant() < 0.0)
    throw InputError("a mesh transform must not be a reflection");
  std::vector<Eigen::Vector3d> moved(vertices_.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) moved[i] = transform * vertices_[i];
  return TriangleMesh(std::move(moved), faces_, face_parts_, part_names_);
}

Eigen::Matrix3d principal_axes(const TriangleMesh& mesh) {
  if (!(mesh.total_area() > 0.0)) return Eigen::Matrix3d::Identity();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) mean += mesh.area(f) * mesh.face_centroid(f);
  mean /= mesh.total_area();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d d = mesh.face_centroid(f) - mean;
    covariance += mesh.area(f) * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues ascend: reversed, the longest axis comes first.
  return solver.eigenvectors().rowwise().reverse();
}

Eigen::Vector3d principal_extents(const TriangleMesh& mesh) {
  const Eigen::Matrix3d axes = principal_axes(mesh);
  Eigen::Vector3d extents;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d direction = axes.col(axis);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : mesh.vertices()) {
      const double t = direction.dot(v);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    extents[axis] = hi - lo;
  }
  return extents;
}

}  // namespace graspmap
