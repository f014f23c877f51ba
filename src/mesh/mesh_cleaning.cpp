#include "graspmap/mesh/mesh_cleaning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "graspmap/core/error.hpp"
#include "mesh_readers.hpp"

namespace graspmap {

namespace {

// Grid cell of a point for tolerance-based merging.
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
/// A well-mixed 64-bit hash (splitmix64's finaliser over the three coordinates): the merge
/// grid's table is indexed by its low bits, which a plain multiply-xor leaves clustered.
std::size_t cell_hash(const CellKey& k) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (const std::int64_t c : {k.x, k.y, k.z}) {
    h ^= static_cast<std::uint64_t>(c) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
  }
  return static_cast<std::size_t>(h);
}

/// The merge grid: the representatives of each occupied cell in insertion order, as one
/// open-addressing table of cells (grown to keep it at most half full) and linked lists through
/// the vertex indices. The standard unordered_map of vectors it replaces allocated once per cell
/// and took over a second for the 3.9 million corners Assimp reads from a 1.3M-triangle OBJ; the
/// lists keep the same order, so the merges are the same.
class MergeGrid {
 public:
  static constexpr std::uint32_t kNone = UINT32_MAX;

  explicit MergeGrid(std::size_t vertices) : next_(vertices, kNone) { resize(1024); }
  /// The first vertex of the cell's list, or kNone.
  std::uint32_t head(const CellKey& cell) const { return slots_[find(cell)].head; }
  std::uint32_t next(std::uint32_t vertex) const { return next_[vertex]; }
  void append(const CellKey& cell, std::uint32_t vertex) {
    Slot& slot = slots_[find(cell)];
    if (slot.head == kNone) {
      slot = {cell, vertex, vertex};
      if (2 * ++used_ > slots_.size()) resize(2 * slots_.size());
      return;
    }
    next_[slot.tail] = vertex;
    slot.tail = vertex;
  }

 private:
  struct Slot {
    CellKey cell{};
    std::uint32_t head = kNone, tail = kNone;
  };
  /// The cell's slot, or the empty slot where it would go (linear probing).
  std::size_t find(const CellKey& cell) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = cell_hash(cell) & mask;
    while (slots_[s].head != kNone && !(slots_[s].cell == cell)) s = (s + 1) & mask;
    return s;
  }
  void resize(std::size_t size) {
    std::vector<Slot> old(size);
    old.swap(slots_);
    for (const Slot& slot : old)
      if (slot.head != kNone) slots_[find(slot.cell)] = slot;
  }
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
  std::vector<std::uint32_t> next_;
};

// Maps every vertex to the first earlier vertex within `tolerance` (or itself).
std::vector<std::uint32_t> merge_map(const std::vector<Eigen::Vector3d>& vertices,
                                     double tolerance) {
  std::vector<std::uint32_t> representative(vertices.size());
  const double cell = tolerance > 0.0 ? 2.0 * tolerance : 1.0;
  MergeGrid grid(vertices.size());
  auto cell_of = [cell](const Eigen::Vector3d& p) {
    return CellKey{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                   static_cast<std::int64_t>(std::floor(p.y() / cell)),
                   static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  for (std::uint32_t i = 0; i < vertices.size(); ++i) {
    const CellKey home = cell_of(vertices[i]);
    // A neighbour cell can hold a vertex within the tolerance only if the vertex lies that close
    // to the side they share: skipping the others (19 of the 27 cells with cells of twice the
    // tolerance) changes no merge, since the cells are still searched in the same order.
    bool reach[3][3];
    const std::int64_t home_index[3] = {home.x, home.y, home.z};
    for (int k = 0; k < 3; ++k) {
      const double low = static_cast<double>(home_index[k]) * cell;
      const double slack = tolerance * (1.0 + 1e-6) + 1e-12 * std::abs(vertices[i][k]);
      reach[k][0] = vertices[i][k] - low <= slack;
      reach[k][1] = true;
      reach[k][2] = low + cell - vertices[i][k] <= slack;
    }
    std::uint32_t found = i;
    for (std::int64_t dx = -1; dx <= 1 && found == i; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && found == i; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && found == i; ++dz)
          if (reach[0][dx + 1] && reach[1][dy + 1] && reach[2][dz + 1])
            for (std::uint32_t j = grid.head({home.x + dx, home.y + dy, home.z + dz});
                 j != MergeGrid::kNone; j = grid.next(j))
              if ((vertices[j] - vertices[i]).norm() <= tolerance) {
                found = j;
                break;
              }
    representative[i] = found;
    if (found == i) grid.append(home, i);
  }
  return representative;
}

/// For each face (vertex indices already merged), whether an earlier face has the same three
/// vertices in any order: one sort of (sorted corners, index) instead of a std::set node per face.
std::vector<bool> duplicate_faces(const std::vector<Face>& faces) {
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keyed(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    keyed[f].first = faces[f];
    std::sort(keyed[f].first.begin(), keyed[f].first.end());
    keyed[f].second = static_cast<std::uint32_t>(f);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<bool> duplicate(faces.size(), false);
  for (std::size_t k = 1; k < keyed.size(); ++k)
    if (keyed[k].first == keyed[k - 1].first) duplicate[keyed[k].second] = true;
  return duplicate;
}

/// A mesh's arrays, without the properties TriangleMesh derives from them: cleaning needs only
/// the bounding box.
struct MeshArrays {
  const std::vector<Eigen::Vector3d>& vertices;
  const std::vector<Face>& faces;
  const std::vector<std::uint16_t>& parts;
  const std::vector<std::string>& part_names;
  Eigen::AlignedBox3d bounds;
};

TriangleMesh clean(const MeshArrays& mesh, RepairReport& report, const CleanOptions& options) {
  report = RepairReport{};
  const auto& vertices = mesh.vertices;
  const double diagonal = mesh.bounds.diagonal().norm();
  const std::vector<std::uint32_t> representative =
      merge_map(vertices, options.merge_tolerance * diagonal);
  for (std::uint32_t i = 0; i < representative.size(); ++i)
    if (representative[i] != i) ++report.merged_vertices;

  const double min_area = options.degenerate_area * diagonal * diagonal;
  // First the faces that are not degenerate, then those of them that repeat an earlier one.
  std::vector<Face> faces;
  std::vector<std::uint32_t> source;  // the input face of each kept face
  faces.reserve(mesh.faces.size());
  source.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Face face = mesh.faces[f];
    for (auto& index : face) index = representative[index];
    const bool repeated = face[0] == face[1] || face[1] == face[2] || face[0] == face[2];
    const double area =
        0.5 *
        (vertices[face[1]] - vertices[face[0]]).cross(vertices[face[2]] - vertices[face[0]]).norm();
    if (repeated || !(area > min_area)) {
      ++report.degenerate_faces;
      continue;
    }
    faces.push_back(face);
    source.push_back(static_cast<std::uint32_t>(f));
  }
  const std::vector<bool> duplicate = duplicate_faces(faces);
  std::vector<std::uint16_t> parts;
  std::size_t kept_faces = 0;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (duplicate[k]) {
      ++report.duplicate_faces;
      continue;
    }
    faces[kept_faces++] = faces[k];
    if (!mesh.parts.empty()) parts.push_back(mesh.parts[source[k]]);
  }
  faces.resize(kept_faces);
  faces.shrink_to_fit();
  if (faces.empty()) throw InputError("all faces are degenerate (zero area)");

  // Compact the vertices that faces still use, in their original order.
  std::vector<std::uint32_t> new_index(vertices.size(), UINT32_MAX);
  for (const Face& face : faces)
    for (std::uint32_t index : face) new_index[index] = 0;
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(vertices.size());
  for (std::uint32_t i = 0; i < vertices.size(); ++i) {
    if (new_index[i] == UINT32_MAX) {
      if (representative[i] == i) ++report.unreferenced_vertices;
      continue;
    }
    new_index[i] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(vertices[i]);
  }
  for (Face& face : faces)
    for (auto& index : face) index = new_index[index];
  return TriangleMesh(std::move(kept), std::move(faces), std::move(parts), mesh.part_names);
}

}  // namespace

TriangleMesh clean_mesh(const TriangleMesh& mesh, RepairReport& report,
                        const CleanOptions& options) {
  return clean({mesh.vertices(), mesh.faces(), mesh.face_parts(), mesh.part_names(), mesh.bounds()},
               report, options);
}

TriangleMesh detail::clean_mesh_arrays(std::vector<Eigen::Vector3d> vertices,
                                       std::vector<Face> faces, RepairReport& report,
                                       const CleanOptions& options) {
  check_mesh_arrays(vertices, faces);
  Eigen::AlignedBox3d bounds;
  bounds.setEmpty();
  for (const auto& v : vertices) bounds.extend(v);  // as TriangleMesh computes it
  const std::vector<std::uint16_t> no_parts;
  const std::vector<std::string> no_names;
  return clean({vertices, faces, no_parts, no_names, bounds}, report, options);
}

}  // namespace graspmap
