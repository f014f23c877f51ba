#include "graspmap/core/hdf5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/text.hpp"

namespace graspmap::hdf5 {

static_assert(std::is_same_v<hid_t, std::int64_t>, "the header stores HDF5 identifiers as int64");

namespace {

/// T's HDF5 types: in memory (native) and on file (little-endian).
struct Types {
  hid_t memory;
  hid_t file;
};

template <class T>
Types types() {
  if constexpr (std::is_same_v<T, double>) return {H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE};
  if constexpr (std::is_same_v<T, float>) return {H5T_NATIVE_FLOAT, H5T_IEEE_F32LE};
  if constexpr (std::is_same_v<T, std::uint8_t>) return {H5T_NATIVE_UINT8, H5T_STD_U8LE};
  if constexpr (std::is_same_v<T, std::uint16_t>) return {H5T_NATIVE_UINT16, H5T_STD_U16LE};
  if constexpr (std::is_same_v<T, std::int32_t>) return {H5T_NATIVE_INT32, H5T_STD_I32LE};
  if constexpr (std::is_same_v<T, std::int64_t>) return {H5T_NATIVE_INT64, H5T_STD_I64LE};
  if constexpr (std::is_same_v<T, std::uint64_t>) return {H5T_NATIVE_UINT64, H5T_STD_U64LE};
}

template <class T>
hid_t memory_type() {
  return types<T>().memory;
}

template <class T>
hid_t file_type() {
  return types<T>().file;
}

template <class T>
H5T_class_t type_class() {
  return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
}

/// Owns one HDF5 identifier.
class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

hid_t create_file(const std::filesystem::path& temp, std::uint64_t user_block) {
  if (user_block == 0) return H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  Handle properties(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (H5Pset_userblock(properties.get(), user_block) < 0) return -1;
  return H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, properties.get(), H5P_DEFAULT);
}

hid_t open_file(const std::filesystem::path& path, const std::string& what, Text strings) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path.string(), "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path.string(), "is a directory, not a " + what);
  check_structure(path, strings);
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw FileError(path.string(), "not an HDF5 file (or its header is damaged)");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw FileError(path.string(), "cannot open the HDF5 file: truncated or corrupted");
  return file;
}

}  // namespace

std::unique_lock<std::mutex> lock() {
  static std::mutex mutex;
  std::unique_lock<std::mutex> held(mutex);
  static const bool silenced = [] {
    // No HDF5 clean-up at exit: every file here is closed by its Writer or Reader, and after a
    // close that failed to flush (disk full, a file size limit) HDF5 1.10's exit handler closes
    // the half-closed file again and crashes, turning a one-line error into a segfault. Must
    // come before any other HDF5 call (fails harmlessly if the library is already open).
    H5dont_atexit();
    return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  }();
  (void)silenced;
  return held;
}

// ---- Writer ----

Writer::Writer(const std::filesystem::path& path, const std::filesystem::path& temp,
               std::uint64_t user_block)
    : path_(path.string()), file_(create_file(temp, user_block)) {
  if (file_ < 0) fail("cannot create the HDF5 file");
}

Writer::~Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

void Writer::fail(const std::string& problem) const {
  throw FileError(path_, problem);
}

void Writer::group(const std::string& name) {
  // No modification times in the object headers: the same map gives the same bytes.
  Handle properties(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (!properties.valid() || H5Pset_obj_track_times(properties.get(), false) < 0)
    fail("cannot set up group " + name);
  Handle group(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
               H5Gclose);
  if (!group.valid()) fail("cannot create group " + name);
}

void Writer::string_attribute(const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  std::string fixed = value;  // a fixed-length string of at least one byte, null-padded
  fixed.resize(std::max<std::size_t>(value.size(), 1), '\0');
  H5Tset_size(type.get(), fixed.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(
      H5Acreate2(file_, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), fixed.data()) < 0)
    fail("cannot write attribute " + name);
}

namespace {

template <class T>
bool write_attribute(hid_t file, const std::string& name, hid_t space, const T* values) {
  Handle attribute(H5Acreate2(file, name.c_str(), file_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  return attribute.valid() && H5Awrite(attribute.get(), memory_type<T>(), values) >= 0;
}

}  // namespace

template <class T>
void Writer::attribute(const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!write_attribute(file_, name, space.get(), &value)) fail("cannot write attribute " + name);
}

template <class T>
void Writer::array_attribute(const std::string& name, const T* values, std::uint64_t count) {
  const hsize_t size = count;
  Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose);
  if (!write_attribute(file_, name, space.get(), values)) fail("cannot write attribute " + name);
}

template <class T>
void Writer::dataset(const std::string& name, const std::vector<T>& values,
                     const std::vector<std::uint64_t>& dims, Storage storage) {
  const std::vector<hsize_t> shape(dims.begin(), dims.end());
  hsize_t count = 1;
  for (const hsize_t d : shape) count *= d;
  if (count != values.size()) fail("dataset " + name + ": shape and data disagree");
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  const bool checksummed = storage == Storage::checksummed;
  // No modification times in the object headers (HDF5 records one per dataset by default):
  // the same data gives the same bytes, so two builds of one map can be compared with cmp.
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!properties.valid() || H5Pset_obj_track_times(properties.get(), false) < 0)
    fail("cannot set up dataset " + name);
  // Chunking (needed by the checksum filter) is impossible for an empty dataset.
  if (checksummed && count > 0) {
    hsize_t row = 1;
    for (std::size_t i = 1; i < shape.size(); ++i) row *= shape[i];
    std::vector<hsize_t> chunk = shape;
    chunk[0] = std::min(shape[0], std::max<hsize_t>(1, kMaxChunkValues / row));
    if (H5Pset_chunk(properties.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 ||
        H5Pset_fletcher32(properties.get()) < 0)
      fail("cannot set up dataset " + name);
  }
  Handle set(H5Dcreate2(file_, name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT,
                        properties.get(), H5P_DEFAULT),
             H5Dclose);
  if (!set.valid() || (count > 0 && H5Dwrite(set.get(), memory_type<T>(), H5S_ALL, H5S_ALL,
                                             H5P_DEFAULT, values.data()) < 0))
    fail("cannot write dataset " + name);
}

void Writer::close() {
  const bool ok = H5Fclose(file_) >= 0;
  file_ = -1;
  if (!ok) fail("cannot flush the HDF5 file (disk full?)");
}

// ---- Reader ----

Reader::Reader(const std::filesystem::path& path, const std::string& what, Text strings)
    : path_(path.string()), file_(open_file(path, what, strings)) {}

Reader::~Reader() {
  H5Fclose(file_);
}

void Reader::fail(const std::string& problem) const {
  throw FileError(path_, problem);
}

bool Reader::has_attribute(const std::string& name) const {
  return H5Aexists(file_, name.c_str()) > 0;
}

hid_t Reader::open_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("attribute " + name + " is missing (truncated or corrupted file)");
  const hid_t attribute = H5Aopen(file_, name.c_str(), H5P_DEFAULT);
  if (attribute < 0) fail("cannot open attribute " + name);
  return attribute;
}

std::string Reader::string_attribute(const std::string& name, Text text) const {
  const Handle attribute(open_attribute(name), H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) fail("attribute " + name + " is not a string");
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0 || (variable > 0) != (text == Text::variable))
    fail("attribute " + name + " is not a " +
         (text == Text::variable ? "variable-length" : "fixed-length") + " string");
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    fail("attribute " + name + " is not a single string");
  std::string value;
  if (text == Text::fixed) {
    // The value is stored in the attribute itself: its size must be what the file holds.
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0 || size > H5Aget_storage_size(attribute.get()))
      fail("attribute " + name + " declares more text than the file holds");
    Handle memory(H5Tcopy(type.get()), H5Tclose);
    value.assign(size, '\0');
    if (H5Aread(attribute.get(), memory.get(), value.data()) < 0)
      fail("cannot read attribute " + name);
    value.resize(std::min(value.find('\0'), value.size()));
  } else {
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    char* data = nullptr;
    const bool read = H5Aread(attribute.get(), memory.get(), &data) >= 0;
    if (read && data != nullptr) value = data;
    if (data != nullptr) H5free_memory(data);
    if (!read || data == nullptr) fail("cannot read attribute " + name);
  }
  // The strings are printed as JSON (map info, capmap info), which must be valid UTF-8.
  if (const auto offset = invalid_utf8_offset(value))
    fail("attribute " + name + " is not valid UTF-8 text (byte " + std::to_string(*offset) + ")");
  return value;
}

template <class T>
T Reader::attribute(const std::string& name) const {
  const Handle attribute(open_attribute(name), H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != type_class<T>())
    fail("attribute " + name + std::string(" is not ") +
         (std::is_floating_point_v<T> ? "a floating-point number" : "an integer"));
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail("attribute " + name + " is not scalar");
  T value{};
  if (H5Aread(attribute.get(), memory_type<T>(), &value) < 0) fail("cannot read attribute " + name);
  return value;
}

template <class T>
std::vector<T> Reader::numeric_attribute(const std::string& name, std::int64_t count) const {
  const Handle attribute(open_attribute(name), H5Aclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    fail("attribute " + name + " is not numeric");
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (points != count)
    fail("attribute " + name + " has " + std::to_string(points) + " values, expected " +
         std::to_string(count));
  std::vector<T> values(static_cast<std::size_t>(count));
  if (H5Aread(attribute.get(), memory_type<T>(), values.data()) < 0)
    fail("cannot read attribute " + name);
  return values;
}

template <class T>
std::vector<T> Reader::dataset(const std::string& name) const {
  return read_dataset<T>(name, nullptr);
}

template <class T>
std::vector<T> Reader::dataset(const std::string& name,
                               const std::vector<std::uint64_t>& dims) const {
  return read_dataset<T>(name, &dims);
}

template <class T>
std::vector<T> Reader::read_dataset(const std::string& name,
                                    const std::vector<std::uint64_t>* dims) const {
  if (H5Lexists(file_, name.c_str(), H5P_DEFAULT) <= 0)
    fail("dataset " + name + " is missing (truncated or corrupted file)");
  Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail("cannot open dataset " + name);
  Handle type(H5Dget_type(set.get()), H5Tclose);
  if (H5Tget_class(type.get()) != type_class<T>()) fail("dataset " + name + " has the wrong type");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> shape(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  std::size_t count = 1;
  if (dims) {
    if (!std::equal(shape.begin(), shape.end(), dims->begin(), dims->end()))
      fail("dataset " + name + " has the wrong shape for the map");
    for (const std::uint64_t d : *dims) count *= static_cast<std::size_t>(d);
  } else {
    if (rank != 1) fail("dataset " + name + " is not 1-D");
    count = static_cast<std::size_t>(shape[0]);
    // A damaged size field must not make us allocate petabytes: the file holds at most its size.
    std::error_code ec;
    const auto file_bytes = std::filesystem::file_size(path_, ec);
    if (ec || count > file_bytes)
      fail("dataset " + name + " claims more values than the file holds");
  }
  // The values must be stored in the file: a dataset can declare any shape and hold nothing
  // (HDF5 then reads fill values), so a small hostile file could make us allocate gigabytes.
  // The formats store their data uncompressed, so the storage holds at least the values' bytes.
  const std::size_t value_bytes = H5Tget_size(type.get());
  if (value_bytes == 0 || count > H5Dget_storage_size(set.get()) / value_bytes)
    fail("dataset " + name + " claims more values than the file holds");
  std::vector<T> values(count);
  if (count > 0 &&
      H5Dread(set.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Handle properties(H5Dget_create_plist(set.get()), H5Pclose);
    const bool checksummed = properties.valid() && H5Pget_nfilters(properties.get()) > 0;
    fail("cannot read dataset " + name +
         (checksummed ? " (checksum mismatch: truncated or corrupted file)"
                      : " (truncated or corrupted file)"));
  }
  return values;
}

// The types the file formats use.
#define GRASPMAP_HDF5_SCALAR(T)                                                                 \
  template void Writer::attribute<T>(const std::string&, T);                                    \
  template void Writer::array_attribute<T>(const std::string&, const T*, std::uint64_t);        \
  template void Writer::dataset<T>(const std::string&, const std::vector<T>&,                   \
                                   const std::vector<std::uint64_t>&, Storage);                 \
  template T Reader::attribute<T>(const std::string&) const;                                    \
  template std::vector<T> Reader::numeric_attribute<T>(const std::string&, std::int64_t) const; \
  template std::vector<T> Reader::dataset<T>(const std::string&) const;                         \
  template std::vector<T> Reader::dataset<T>(const std::string&,                                \
                                             const std::vector<std::uint64_t>&) const;
GRASPMAP_HDF5_SCALAR(double)
GRASPMAP_HDF5_SCALAR(float)
GRASPMAP_HDF5_SCALAR(std::uint8_t)
GRASPMAP_HDF5_SCALAR(std::uint16_t)
GRASPMAP_HDF5_SCALAR(std::int32_t)
GRASPMAP_HDF5_SCALAR(std::int64_t)
GRASPMAP_HDF5_SCALAR(std::uint64_t)
#undef GRASPMAP_HDF5_SCALAR

// ---- seal ----

namespace {

std::string seal_text(const SealedFormat& format, std::size_t file_bytes, std::uint64_t hash) {
  return std::string(format.name) + "\nformat_version " + std::to_string(format.version) +
         "\nbytes " + std::to_string(file_bytes) + "\nfnv1a64 " + hex16(hash) + "\n";
}

/// "grasp map" -> "grasp-map".
std::string hyphenated(std::string text) {
  std::replace(text.begin(), text.end(), ' ', '-');
  return text;
}

}  // namespace

void write_seal(const SealedFormat& format, const std::filesystem::path& path,
                const std::filesystem::path& temp) {
  const std::string bytes = read_file(temp);
  if (bytes.size() < kSealBytes) throw FileError(path.string(), "HDF5 wrote no user block");
  std::string seal =
      seal_text(format, bytes.size(), fnv1a(std::string_view(bytes).substr(kSealBytes)));
  seal.resize(kSealBytes, '\0');
  std::fstream file(temp, std::ios::in | std::ios::out | std::ios::binary);
  file.write(seal.data(), static_cast<std::streamsize>(seal.size()));
  file.flush();
  if (!file) throw FileError(path.string(), "cannot write the file's seal");
}

int check_seal(const SealedFormat& format, const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string what = format.what;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(where, "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw FileError(where, "is a directory, not a " + what);
  const std::string bytes = read_file(path);
  constexpr std::string_view kHdf5Signature("\x89HDF\r\n\x1a\n", 8);
  if (format.unsealed != nullptr && std::string_view(bytes).substr(0, 8) == kHdf5Signature)
    throw FileError(where, format.unsealed);
  const std::string seal = bytes.substr(0, std::min<std::size_t>(kSealBytes, bytes.size()));
  std::istringstream in(seal.substr(0, seal.find('\0')));
  std::string name, version_key, size_key, hash_key, hash;
  int version = 0;
  std::size_t size = 0;
  std::getline(in, name);
  if (name != format.name)
    throw FileError(
        where, bytes.empty() ? "empty file, not a " + what
                             : "not a graspmap " + what + " (no " + hyphenated(what) + " header)");
  in >> version_key >> version >> size_key >> size >> hash_key >> hash;
  if (!in || version_key != "format_version" || size_key != "bytes" || hash_key != "fnv1a64")
    throw FileError(where, "damaged " + hyphenated(what) + " header");
  if (version < format.first_readable || version > format.version)
    throw FileError(where, what + " format version " + std::to_string(version) +
                               ", this graspmap reads " +
                               (format.first_readable == format.version
                                    ? std::to_string(format.version)
                                    : std::to_string(format.first_readable) + " to " +
                                          std::to_string(format.version)));
  if (bytes.size() != size)
    throw FileError(where, "truncated or extended file: " + std::to_string(bytes.size()) +
                               " bytes, the header says " + std::to_string(size));
  if (bytes.size() < kSealBytes || hex16(fnv1a(std::string_view(bytes).substr(kSealBytes))) != hash)
    throw FileError(where, "corrupted file (checksum mismatch)");
  return version;
}

}  // namespace graspmap::hdf5
