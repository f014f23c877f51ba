#include "graspmap/capability/map_file.hpp"

#include <hdf5.h>

#include <array>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/version.hpp"

namespace graspmap {

namespace {

constexpr const char* kFormatName = "graspmap capability map";
constexpr const char* kComplete = "complete";
constexpr const char* kCheckpoint = "checkpoint";

/// The HDF5 library of Debian is not built thread-safe: every call from this file holds this lock.
std::mutex& hdf5_mutex() {
  static std::mutex mutex;
  return mutex;
}

/// Silences HDF5's own error printing once: errors are reported as FileError with our message.
void silence_hdf5() {
  static const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

/// Owns one HDF5 identifier.
class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now, reporting failure (a file's close flushes it).
  bool close() {
    const bool ok = id_ < 0 || close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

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

class Writer {
 public:
  Writer(const std::filesystem::path& path, const std::filesystem::path& temp)
      : path_(path.string()),
        file_(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose) {
    if (!file_.valid()) fail("cannot create HDF5 file");
  }

  void string_attribute(const char* name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attribute(
        H5Acreate2(file_.get(), name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const char* data = value.c_str();
    if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &data) < 0)
      fail(std::string("cannot write attribute ") + name);
  }

  template <class T>
  void numeric_attribute(const char* name, const T* values, hsize_t count) {
    Handle space(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
                 H5Sclose);
    Handle attribute(
        H5Acreate2(file_.get(), name, file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), memory_type<T>(), values) < 0)
      fail(std::string("cannot write attribute ") + name);
  }

  template <class T>
  void dataset(const char* name, const std::vector<T>& values, std::vector<hsize_t> dims) {
    Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Handle set(H5Dcreate2(file_.get(), name, file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT),
               H5Dclose);
    if (!set.valid() || (!values.empty() && H5Dwrite(set.get(), memory_type<T>(), H5S_ALL, H5S_ALL,
                                                     H5P_DEFAULT, values.data()) < 0))
      fail(std::string("cannot write dataset ") + name);
  }

  void close() {
    if (!file_.close()) fail("cannot finish HDF5 file (disk full?)");
  }

  template <class T>
  static hid_t memory_type() {
    if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
    if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
    if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
    if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
    if constexpr (std::is_same_v<T, std::uint16_t>) return H5T_NATIVE_UINT16;
  }
  template <class T>
  static hid_t file_type() {
    if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
    if constexpr (std::is_same_v<T, float>) return H5T_IEEE_F32LE;
    if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_STD_U8LE;
    if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
    if constexpr (std::is_same_v<T, std::uint16_t>) return H5T_STD_U16LE;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw FileError(path_, problem); }
  std::string path_;
  Handle file_;
};

void write_map(const std::filesystem::path& path, const ReachabilitySphereMap& spheres,
               const CapabilityMap* shapes) {
  const StoredSpheres stored = pack(spheres);
  StoredShapes stored_shapes;
  if (shapes) stored_shapes = flatten(*shapes);
  const std::string hash = content_hash(stored, shapes ? &stored_shapes : nullptr);
  const MapHeader& header = spheres.header();
  const auto voxels = static_cast<hsize_t>(header.grid.size());

  std::lock_guard<std::mutex> lock(hdf5_mutex());
  silence_hdf5();
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    Writer out(path, temp);
    out.string_attribute("format", kFormatName);
    const std::int32_t version = kCapabilityFormatVersion;
    out.numeric_attribute("format_version", &version, 1);
    out.string_attribute("content", shapes ? kComplete : kCheckpoint);
    out.string_attribute("content_hash", hash);
    out.string_attribute("graspmap_version", graspmap::version());
    out.string_attribute("arm", header.arm.arm);
    out.string_attribute("base_link", header.arm.base_link);
    out.string_attribute("tip_link", header.arm.tip_link);
    out.string_attribute("arm_model_hash", header.arm.model_hash);
    out.string_attribute("solver", header.arm.solver);
    out.string_attribute("tcp_convention", header.tcp_convention);
    const double edge = header.grid.edge();
    out.numeric_attribute("voxel_size", &edge, 1);
    const std::int32_t sampling[2] = {header.points, header.rolls};
    out.numeric_attribute("points", &sampling[0], 1);
    out.numeric_attribute("rolls", &sampling[1], 1);
    out.numeric_attribute("grid_origin", header.grid.origin().data(), 3);
    const std::int32_t dims[3] = {header.grid.dims()[0], header.grid.dims()[1],
                                  header.grid.dims()[2]};
    out.numeric_attribute("grid_dims", dims, 3);
    out.numeric_attribute("reach_center", header.reach.center.data(), 3);
    out.numeric_attribute("reach_radius", &header.reach.radius, 1);

    std::vector<double> directions;
    for (const auto& d : spheres.directions())
      directions.insert(directions.end(), d.data(), d.data() + 3);
    out.dataset("sphere_directions", directions, {static_cast<hsize_t>(header.points), 3});
    out.dataset("voxel_status", stored.status, {voxels});
    out.dataset("reachability", stored.packed,
                {voxels, static_cast<hsize_t>(stored.bytes_per_voxel)});
    if (shapes) {
      const double mean_sfe = shapes->mean_sfe();
      out.numeric_attribute("mean_sfe", &mean_sfe, 1);
      out.dataset("reachability_index", stored_shapes.index, {voxels});
      out.dataset("shape_type", stored_shapes.type, {voxels});
      out.dataset("shape_axis", stored_shapes.axis, {voxels, 3});
      out.dataset("shape_angle", stored_shapes.angle, {voxels});
      out.dataset("sfe", stored_shapes.sfe, {voxels});
    }
    out.close();
  });
}

// ---- reading ----

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path)
      : path_(path.string()), file_(open_checked(path), H5Fclose) {}

  std::string string_attribute(const char* name) const {
    Handle attribute = open_attribute(name);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
      fail(std::string("attribute ") + name + " is not a string");
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != 1)
      fail(std::string("attribute ") + name + " is not a single string");
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    char* data = nullptr;
    if (H5Aread(attribute.get(), memory.get(), &data) < 0 || data == nullptr)
      fail(std::string("cannot read attribute ") + name);
    std::string value(data);
    H5free_memory(data);
    return value;
  }

  template <class T>
  std::vector<T> numeric_attribute(const char* name, hssize_t count) const {
    Handle attribute = open_attribute(name);
    Handle space(H5Aget_space(attribute.get()), H5Sclose);
    Handle type(H5Aget_type(attribute.get()), H5Tclose);
    const H5T_class_t type_class = H5Tget_class(type.get());
    if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
      fail(std::string("attribute ") + name + " is not numeric");
    if (H5Sget_simple_extent_npoints(space.get()) != count)
      fail(std::string("attribute ") + name + " has " +
           std::to_string(H5Sget_simple_extent_npoints(space.get())) + " values, expected " +
           std::to_string(count));
    std::vector<T> values(static_cast<std::size_t>(count));
    if (H5Aread(attribute.get(), Writer::memory_type<T>(), values.data()) < 0)
      fail(std::string("cannot read attribute ") + name);
    return values;
  }

  template <class T>
  std::vector<T> dataset(const char* name, const std::vector<hsize_t>& dims) const {
    if (H5Lexists(file_.get(), name, H5P_DEFAULT) <= 0)
      fail(std::string("dataset ") + name + " is missing");
    Handle set(H5Dopen2(file_.get(), name, H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail(std::string("cannot open dataset ") + name);
    Handle space(H5Dget_space(set.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> actual(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank >= 0) H5Sget_simple_extent_dims(space.get(), actual.data(), nullptr);
    if (actual != dims) fail(std::string("dataset ") + name + " has the wrong shape for the map");
    std::size_t count = 1;
    for (hsize_t d : dims) count *= static_cast<std::size_t>(d);
    std::vector<T> values(count);
    if (count > 0 && H5Dread(set.get(), Writer::memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                             values.data()) < 0)
      fail(std::string("cannot read dataset ") + name + " (truncated or corrupted file)");
    return values;
  }

  [[noreturn]] void fail(const std::string& problem) const { throw FileError(path_, problem); }

 private:
  Handle open_attribute(const char* name) const {
    if (H5Aexists(file_.get(), name) <= 0) fail(std::string("attribute ") + name + " is missing");
    Handle attribute(H5Aopen(file_.get(), name, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) fail(std::string("cannot open attribute ") + name);
    return attribute;
  }

  static hid_t open_checked(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw FileError(path.string(), "no such file");
    if (std::filesystem::is_directory(path, ec))
      throw FileError(path.string(), "is a directory, not a capability map");
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw FileError(path.string(), "not an HDF5 file (or its header is damaged)");
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      throw FileError(path.string(), "cannot open the HDF5 file: truncated or corrupted");
    return file;
  }

  std::string path_;
  Handle file_;
};

struct LoadedFile {
  MapHeader header;
  StoredSpheres spheres;
  StoredShapes shapes;
  bool complete = false;
};

LoadedFile read_map(const std::filesystem::path& path, bool allow_incomplete) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  silence_hdf5();
  const Reader in(path);
  LoadedFile loaded;
  const std::string format = in.string_attribute("format");
  if (format != kFormatName) in.fail("not a graspmap capability map (format '" + format + "')");
  const int version = in.numeric_attribute<std::int32_t>("format_version", 1)[0];
  if (version != kCapabilityFormatVersion)
    in.fail("capability map format version " + std::to_string(version) + ", this graspmap reads " +
            std::to_string(kCapabilityFormatVersion));
  const std::string content = in.string_attribute("content");
  if (content != kComplete && content != kCheckpoint) in.fail("unknown content '" + content + "'");
  loaded.complete = content == kComplete;
  if (!loaded.complete && !allow_incomplete)
    in.fail(
        "is a build checkpoint, not a finished capability map (rerun capmap build to finish it)");

  MapHeader& header = loaded.header;
  header.arm.arm = in.string_attribute("arm");
  header.arm.base_link = in.string_attribute("base_link");
  header.arm.tip_link = in.string_attribute("tip_link");
  header.arm.model_hash = in.string_attribute("arm_model_hash");
  header.arm.solver = in.string_attribute("solver");
  header.tcp_convention = in.string_attribute("tcp_convention");
  header.points = in.numeric_attribute<std::int32_t>("points", 1)[0];
  header.rolls = in.numeric_attribute<std::int32_t>("rolls", 1)[0];
  const double edge = in.numeric_attribute<double>("voxel_size", 1)[0];
  const auto origin = in.numeric_attribute<double>("grid_origin", 3);
  const auto dims = in.numeric_attribute<std::int32_t>("grid_dims", 3);
  const auto center = in.numeric_attribute<double>("reach_center", 3);
  header.reach.radius = in.numeric_attribute<double>("reach_radius", 1)[0];
  header.reach.center = Eigen::Vector3d(center[0], center[1], center[2]);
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
      in.dataset<double>("sphere_directions", {static_cast<hsize_t>(header.points), 3});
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
  const auto voxels = static_cast<hsize_t>(header.grid.size());
  loaded.spheres.bytes_per_voxel = (static_cast<std::size_t>(header.points) + 7) / 8;
  loaded.spheres.status = in.dataset<std::uint8_t>("voxel_status", {voxels});
  loaded.spheres.packed = in.dataset<std::uint8_t>(
      "reachability", {voxels, static_cast<hsize_t>(loaded.spheres.bytes_per_voxel)});
  if (loaded.complete) {
    StoredShapes& shapes = loaded.shapes;
    shapes.index = in.dataset<float>("reachability_index", {voxels});
    shapes.type = in.dataset<std::uint8_t>("shape_type", {voxels});
    shapes.axis = in.dataset<double>("shape_axis", {voxels, 3});
    shapes.angle = in.dataset<double>("shape_angle", {voxels});
    shapes.sfe = in.dataset<float>("sfe", {voxels});
  }
  const std::string stored_hash = in.string_attribute("content_hash");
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
