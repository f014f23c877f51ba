#include "graspmap/capability/map_file.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/hdf5_file.hpp"
#include "graspmap/core/version.hpp"

namespace graspmap {

namespace {

constexpr const char* kFormatName = "graspmap capability map";
// Sealed like the grasp map since version 2: a damaged file is refused before HDF5 parses it
// (HDF5 crashed on a damaged global heap of a version 1 file, tests/fuzz/regressions). Version
// 1 files had no seal, so nothing can check them before HDF5 does: they are refused unread.
constexpr hdf5::SealedFormat kSeal{
    kFormatName, "capability map", kCapabilityFormatVersion, kCapabilityFormatVersion,
    "an HDF5 file without a seal: a capability map of format version 1 (written by an older "
    "graspmap), which this graspmap does not read because HDF5 can crash on a damaged one, or no "
    "capability map at all; rebuild it with 'graspmap capmap build'"};
// Version 2's strings are fixed-length: HDF5 reads them from the attribute itself, not from its
// global heap, whose lengths it trusts (a damaged heap behind a valid seal crashed H5Aread in
// H5HG_read, tests/fuzz/regressions/capability_map_sealed).
constexpr auto kText = hdf5::Text::fixed;
constexpr const char* kComplete = "complete";
constexpr const char* kCheckpoint = "checkpoint";

/// The voxel data as stored: bitsets packed into bytes (bit j of point j at byte j / 8, bit
/// j % 8: numpy.unpackbits(..., bitorder="little")).
struct StoredSpheres {
  std::vector<std::uint8_t> status;
  std::vector<std::uint8_t> packed;
  std::size_t bytes_per_voxel = 0;
};

StoredSpheres pack(const ReachabilitySphereMap& spheres) {
  StoredSpheres stored;
  stored.status = spheres.statuses();
  stored.bytes_per_voxel = (static_cast<std::size_t>(spheres.points()) + 7) / 8;
  const std::size_t voxels = spheres.grid().size();
  stored.packed.assign(voxels * stored.bytes_per_voxel, 0);
  const auto& bits = spheres.bits();
  const std::size_t words = spheres.words_per_voxel();
  for (std::size_t v = 0; v < voxels; ++v)
    for (std::size_t b = 0; b < stored.bytes_per_voxel; ++b)
      stored.packed[v * stored.bytes_per_voxel + b] =
          static_cast<std::uint8_t>(bits[v * words + b / 8] >> (8 * (b % 8)));
  return stored;
}

std::vector<std::uint64_t> unpack(const StoredSpheres& stored, std::size_t voxels,
                                  std::size_t words) {
  std::vector<std::uint64_t> bits(voxels * words, 0);
  for (std::size_t v = 0; v < voxels; ++v)
    for (std::size_t b = 0; b < stored.bytes_per_voxel; ++b)
      bits[v * words + b / 8] |= std::uint64_t{stored.packed[v * stored.bytes_per_voxel + b]}
                                 << (8 * (b % 8));
  return bits;
}

struct StoredShapes {
  std::vector<std::uint8_t> type;
  std::vector<double> axis;  ///< 3 per voxel
  std::vector<double> angle;
  std::vector<float> index;
  std::vector<float> sfe;
};

StoredShapes flatten(const CapabilityMap& map) {
  StoredShapes stored;
  for (const Shape& shape : map.shapes()) {
    stored.type.push_back(static_cast<std::uint8_t>(shape.kind));
    for (int c = 0; c < 3; ++c) stored.axis.push_back(shape.axis[c]);
    stored.angle.push_back(shape.angle);
  }
  stored.index = map.reachability_indices();
  stored.sfe = map.sfes();
  return stored;
}

/// FNV-1a 64 over the stored arrays' bytes: the content hash stored with the data it covers.
std::string content_hash(const StoredSpheres& spheres, const StoredShapes* shapes) {
  Fnv1a hash;
  auto add = [&hash](const auto& values) {
    hash.bytes(values.data(), values.size() * sizeof(values[0]));
  };
  add(spheres.status);
  add(spheres.packed);
  if (shapes) {
    add(shapes->type);
    add(shapes->axis);
    add(shapes->angle);
    add(shapes->index);
    add(shapes->sfe);
  }
  return hex16(hash.value());
}

// ---- writing ----

/// The HDF5 part of the file, after the user block of the seal.
void write_datasets(const std::filesystem::path& path, const std::filesystem::path& temp,
                    const ReachabilitySphereMap& spheres, const CapabilityMap* shapes,
                    const StoredSpheres& stored, const StoredShapes& stored_shapes,
                    const std::string& hash) {
  const MapHeader& header = spheres.header();
  const std::uint64_t voxels = header.grid.size();
  const auto points = static_cast<std::uint64_t>(header.points);
  constexpr auto kContiguous = hdf5::Storage::contiguous;
  hdf5::Writer out(path, temp, hdf5::kSealBytes);
  out.string_attribute("format", kFormatName);
  out.attribute<std::int32_t>("format_version", kCapabilityFormatVersion);
  out.string_attribute("content", shapes ? kComplete : kCheckpoint);
  out.string_attribute("content_hash", hash);
  out.string_attribute("graspmap_version", graspmap::version());
  out.string_attribute("arm", header.arm.arm);
  out.string_attribute("base_link", header.arm.base_link);
  out.string_attribute("tip_link", header.arm.tip_link);
  out.string_attribute("arm_model_hash", header.arm.model_hash);
  out.string_attribute("solver", header.arm.solver);
  out.string_attribute("tcp_convention", header.tcp_convention);
  out.attribute<double>("voxel_size", header.grid.edge());
  out.attribute<std::int32_t>("points", header.points);
  out.attribute<std::int32_t>("rolls", header.rolls);
  out.array_attribute("grid_origin", header.grid.origin().data(), 3);
  const std::int32_t dims[3] = {header.grid.dims()[0], header.grid.dims()[1],
                                header.grid.dims()[2]};
  out.array_attribute("grid_dims", dims, 3);
  out.array_attribute("reach_center", header.reach.center.data(), 3);
  out.attribute<double>("reach_radius", header.reach.radius);

  std::vector<double> directions;
  for (const auto& d : spheres.directions())
    directions.insert(directions.end(), d.data(), d.data() + 3);
  out.dataset("sphere_directions", directions, {points, 3}, kContiguous);
  out.dataset("voxel_status", stored.status, {voxels}, kContiguous);
  out.dataset("reachability", stored.packed, {voxels, stored.bytes_per_voxel}, kContiguous);
  if (shapes) {
    out.attribute<double>("mean_sfe", shapes->mean_sfe());
    out.dataset("reachability_index", stored_shapes.index, {voxels}, kContiguous);
    out.dataset("shape_type", stored_shapes.type, {voxels}, kContiguous);
    out.dataset("shape_axis", stored_shapes.axis, {voxels, 3}, kContiguous);
    out.dataset("shape_angle", stored_shapes.angle, {voxels}, kContiguous);
    out.dataset("sfe", stored_shapes.sfe, {voxels}, kContiguous);
  }
  out.close();
}

void write_map(const std::filesystem::path& path, const ReachabilitySphereMap& spheres,
               const CapabilityMap* shapes) {
  const StoredSpheres stored = pack(spheres);
  StoredShapes stored_shapes;
  if (shapes) stored_shapes = flatten(*shapes);
  const std::string hash = content_hash(stored, shapes ? &stored_shapes : nullptr);
  const auto held = hdf5::lock();
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    write_datasets(path, temp, spheres, shapes, stored, stored_shapes, hash);
    hdf5::write_seal(kSeal, path, temp);
  });
}

// ---- reading ----

struct LoadedFile {
  MapHeader header;
  StoredSpheres spheres;
  StoredShapes shapes;
  bool complete = false;
};

LoadedFile read_map(const std::filesystem::path& path, bool allow_incomplete) {
  hdf5::check_seal(kSeal, path);
  const auto held = hdf5::lock();
  const hdf5::Reader in(path, "capability map", kText);
  LoadedFile loaded;
  const std::string format = in.string_attribute("format", kText);
  if (format != kFormatName) in.fail("not a graspmap capability map (format '" + format + "')");
  const int version = in.numeric_attribute<std::int32_t>("format_version", 1)[0];
  if (version != kCapabilityFormatVersion)
    in.fail("capability map format version " + std::to_string(version) + ", this graspmap reads " +
            std::to_string(kCapabilityFormatVersion));
  const std::string content = in.string_attribute("content", kText);
  if (content != kComplete && content != kCheckpoint) in.fail("unknown content '" + content + "'");
  loaded.complete = content == kComplete;
  if (!loaded.complete && !allow_incomplete)
    in.fail(
        "is a build checkpoint, not a finished capability map (rerun capmap build to finish it)");

  MapHeader& header = loaded.header;
  header.arm.arm = in.string_attribute("arm", kText);
  header.arm.base_link = in.string_attribute("base_link", kText);
  header.arm.tip_link = in.string_attribute("tip_link", kText);
  header.arm.model_hash = in.string_attribute("arm_model_hash", kText);
  header.arm.solver = in.string_attribute("solver", kText);
  header.tcp_convention = in.string_attribute("tcp_convention", kText);
  header.points = in.numeric_attribute<std::int32_t>("points", 1)[0];
  header.rolls = in.numeric_attribute<std::int32_t>("rolls", 1)[0];
  const double edge = in.numeric_attribute<double>("voxel_size", 1)[0];
  const auto origin = in.numeric_attribute<double>("grid_origin", 3);
  const auto dims = in.numeric_attribute<std::int32_t>("grid_dims", 3);
  const auto center = in.numeric_attribute<double>("reach_center", 3);
  header.reach.radius = in.numeric_attribute<double>("reach_radius", 1)[0];
  header.reach.center = Eigen::Vector3d(center[0], center[1], center[2]);
  // The reach sphere bounds the planner's reach prefilter: NaN there passes or rejects anything.
  if (!header.reach.center.allFinite() || !std::isfinite(header.reach.radius) ||
      !(header.reach.radius > 0.0))
    in.fail("the arm's reach sphere (reach_center, reach_radius) is not finite and positive");
  try {
    MapSettings{edge, header.points, header.rolls, 0}.validate();
    header.grid = VoxelGrid(Eigen::Vector3d(origin[0], origin[1], origin[2]), edge,
                            {dims[0], dims[1], dims[2]});
  } catch (const InputError& e) {
    in.fail(std::string("invalid map parameters: ") + e.what());
  }

  // The directions are derived data, stored for h5py users; a mismatch means a foreign or
  // damaged file.
  const auto stored_directions =
      in.dataset<double>("sphere_directions", {static_cast<std::uint64_t>(header.points), 3});
  const auto directions = golden_spiral_directions(header.points);
  for (std::size_t i = 0; i < directions.size(); ++i)
    if ((Eigen::Vector3d(stored_directions[3 * i], stored_directions[3 * i + 1],
                         stored_directions[3 * i + 2]) -
         directions[i])
            .norm() > 1e-12)
      in.fail("sphere_directions are not the golden-spiral points this format uses");

  // A hostile header could declare a huge grid backed by no data; 1 cm voxels need 8 M.
  constexpr std::size_t kMaxVoxels = std::size_t{64} << 20;
  if (header.grid.size() > kMaxVoxels)
    in.fail("voxel grid of " + std::to_string(header.grid.size()) + " voxels is too large");
  const std::uint64_t voxels = header.grid.size();
  loaded.spheres.bytes_per_voxel = (static_cast<std::size_t>(header.points) + 7) / 8;
  loaded.spheres.status = in.dataset<std::uint8_t>("voxel_status", {voxels});
  loaded.spheres.packed =
      in.dataset<std::uint8_t>("reachability", {voxels, loaded.spheres.bytes_per_voxel});
  if (loaded.complete) {
    StoredShapes& shapes = loaded.shapes;
    shapes.index = in.dataset<float>("reachability_index", {voxels});
    shapes.type = in.dataset<std::uint8_t>("shape_type", {voxels});
    shapes.axis = in.dataset<double>("shape_axis", {voxels, 3});
    shapes.angle = in.dataset<double>("shape_angle", {voxels});
    shapes.sfe = in.dataset<float>("sfe", {voxels});
  }
  const std::string stored_hash = in.string_attribute("content_hash", kText);
  if (stored_hash != content_hash(loaded.spheres, loaded.complete ? &loaded.shapes : nullptr))
    in.fail("content hash mismatch: the map data is corrupted");
  return loaded;
}

ReachabilitySphereMap to_sphere_map(const std::filesystem::path& path, LoadedFile& loaded) {
  ReachabilitySphereMap spheres(loaded.header);
  try {
    spheres.restore(std::move(loaded.spheres.status),
                    unpack(loaded.spheres, loaded.header.grid.size(), spheres.words_per_voxel()));
  } catch (const InputError& e) {
    throw FileError(path.string(), e.what());
  }
  if (loaded.complete && !spheres.complete())
    throw FileError(path.string(), "marked complete but some voxels were never sampled");
  return spheres;
}

}  // namespace

void save_capability_file(const std::filesystem::path& path, const ReachabilitySphereMap& spheres,
                          const CapabilityMap& shapes) {
  if (!spheres.complete()) throw InputError("cannot save an incomplete map as a capability map");
  if (!(shapes.header().grid == spheres.grid()))
    throw InputError("the shapes were not fitted to this sphere map");
  write_map(path, spheres, &shapes);
}

void save_checkpoint(const std::filesystem::path& path, const ReachabilitySphereMap& spheres) {
  write_map(path, spheres, nullptr);
}

ReachabilitySphereMap load_sphere_map(const std::filesystem::path& path, bool allow_incomplete) {
  LoadedFile loaded = read_map(path, allow_incomplete);
  return to_sphere_map(path, loaded);
}

CapabilityMap load_capability_map(const std::filesystem::path& path) {
  LoadedFile loaded = read_map(path, false);
  const MapHeader header = loaded.header;
  // Cross-check the stored data against itself: every sampled voxel's index must follow from
  // its bitset, every other voxel must be empty.
  const ReachabilitySphereMap spheres = to_sphere_map(path, loaded);
  std::vector<Shape> shapes(header.grid.size());
  for (std::size_t v = 0; v < shapes.size(); ++v) {
    if (loaded.shapes.type[v] > static_cast<std::uint8_t>(ShapeKind::band))
      throw FileError(path.string(), "unknown shape type " + std::to_string(loaded.shapes.type[v]));
    shapes[v].kind = static_cast<ShapeKind>(loaded.shapes.type[v]);
    shapes[v].axis = Eigen::Vector3d(loaded.shapes.axis[3 * v], loaded.shapes.axis[3 * v + 1],
                                     loaded.shapes.axis[3 * v + 2]);
    shapes[v].angle = loaded.shapes.angle[v];
    const bool sampled = spheres.status(v) == ReachabilitySphereMap::Status::sampled;
    const int reached = sampled ? spheres.reachable_count(v) : 0;
    if ((reached == 0) != (shapes[v].kind == ShapeKind::empty) ||
        std::abs(loaded.shapes.index[v] - static_cast<float>(100.0 * reached / header.points)) >
            1e-3f)
      throw FileError(path.string(), "voxel " + std::to_string(v) +
                                         ": shape or reachability index disagrees with its sphere");
  }
  try {
    return CapabilityMap(header, std::move(shapes), std::move(loaded.shapes.index),
                         std::move(loaded.shapes.sfe));
  } catch (const InputError& e) {
    throw FileError(path.string(), e.what());
  }
}

void require_same_arm(const std::filesystem::path& path, const MapHeader& header,
                      const OracleDescription& expected) {
  if (header.arm.model_hash != expected.model_hash)
    throw FileError(path.string(), "was built for another arm model (hash " +
                                       header.arm.model_hash + ", this arm " + expected.model_hash +
                                       ")");
  if (header.arm.base_link != expected.base_link || header.arm.tip_link != expected.tip_link)
    throw FileError(path.string(), "was built for the chain " + header.arm.base_link + " -> " +
                                       header.arm.tip_link + ", not " + expected.base_link +
                                       " -> " + expected.tip_link);
}

}  // namespace graspmap
