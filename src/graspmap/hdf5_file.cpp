#include "hdf5_file.hpp"

#include <algorithm>
#include <type_traits>

#include "graspmap/core/error.hpp"

namespace graspmap::hdf5 {

namespace {

template <class T>
hid_t memory_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_NATIVE_UINT64;
}

template <class T>
hid_t file_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_STD_I64LE;
  if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_STD_U64LE;
}

template <class T>
H5T_class_t type_class() {
  return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
}

// Largest chunk of a per-face dataset: 64 Ki values (512 KiB), a fraction of a big scan's map.
constexpr hsize_t kMaxChunk = 65536;

}  // namespace

std::unique_lock<std::mutex> lock() {
  static std::mutex mutex;
  std::unique_lock<std::mutex> held(mutex);
  static const bool silenced = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)silenced;
  return held;
}

bool Handle::close() {
  const bool ok = id_ < 0 || close_(id_) >= 0;
  id_ = -1;
  return ok;
}

// ---- Writer ----

namespace {

hid_t create_file(const std::filesystem::path& temp, hsize_t user_block) {
  Handle properties(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (user_block > 0 && H5Pset_userblock(properties.get(), user_block) < 0) return -1;
  return H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, properties.get(), H5P_DEFAULT);
}

}  // namespace

Writer::Writer(const std::filesystem::path& path, const std::filesystem::path& temp,
               hsize_t user_block)
    : path_(path.string()), file_(create_file(temp, user_block), H5Fclose) {
  if (!file_.valid()) fail("cannot create the HDF5 file");
}

void Writer::fail(const std::string& problem) const {
  throw FileError(path_, problem);
}

void Writer::group(const std::string& name) {
  Handle group(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Gclose);
  if (!group.valid()) fail("cannot create group " + name);
}

void Writer::string_attribute(const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(
      H5Acreate2(file_.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  const char* data = value.c_str();
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &data) < 0)
    fail("cannot write attribute " + name);
}

template <class T>
void Writer::attribute(const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(
      H5Acreate2(file_.get(), name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), memory_type<T>(), &value) < 0)
    fail("cannot write attribute " + name);
}

template <class T>
void Writer::dataset(const std::string& name, const std::vector<T>& values) {
  const hsize_t count = values.size();
  Handle space(H5Screate_simple(1, &count, nullptr), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // Chunking (needed by the checksum filter) is impossible for an empty dataset.
  if (count > 0) {
    const hsize_t chunk = std::min(count, kMaxChunk);
    if (H5Pset_chunk(properties.get(), 1, &chunk) < 0 || H5Pset_fletcher32(properties.get()) < 0)
      fail("cannot set up dataset " + name);
  }
  Handle set(H5Dcreate2(file_.get(), name.c_str(), file_type<T>(), space.get(), H5P_DEFAULT,
                        properties.get(), H5P_DEFAULT),
             H5Dclose);
  if (!set.valid() || (count > 0 && H5Dwrite(set.get(), memory_type<T>(), H5S_ALL, H5S_ALL,
                                             H5P_DEFAULT, values.data()) < 0))
    fail("cannot write dataset " + name);
}

void Writer::close() {
  if (!file_.close()) fail("cannot flush the HDF5 file");
}

// ---- Reader ----

namespace {

hid_t open_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path.string(), "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path.string(), "is a directory, not a grasp map");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw FileError(path.string(), "not an HDF5 file (or its header is damaged)");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw FileError(path.string(), "cannot open the HDF5 file: truncated or corrupted");
  return file;
}

}  // namespace

Reader::Reader(const std::filesystem::path& path)
    : path_(path.string()), file_(open_file(path), H5Fclose) {}

void Reader::fail(const std::string& problem) const {
  throw FileError(path_, problem);
}

bool Reader::has_attribute(const std::string& name) const {
  return H5Aexists(file_.get(), name.c_str()) > 0;
}

Handle Reader::open_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("attribute " + name + " is missing (truncated or corrupted file)");
  Handle attribute(H5Aopen(file_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) fail("cannot open attribute " + name);
  return attribute;
}

std::string Reader::string_attribute(const std::string& name) const {
  const Handle attribute = open_attribute(name);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
    fail("attribute " + name + " is not a string");
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail("attribute " + name + " is not scalar");
  Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(memory.get(), H5T_VARIABLE);
  H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
  char* data = nullptr;
  if (H5Aread(attribute.get(), memory.get(), &data) < 0 || data == nullptr)
    fail("cannot read attribute " + name);
  std::string value(data);
  H5free_memory(data);
  return value;
}

template <class T>
T Reader::attribute(const std::string& name) const {
  const Handle attribute = open_attribute(name);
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
std::vector<T> Reader::dataset(const std::string& name) const {
  if (H5Lexists(file_.get(), name.c_str(), H5P_DEFAULT) <= 0)
    fail("dataset " + name + " is missing (truncated or corrupted file)");
  Handle set(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail("cannot open dataset " + name);
  Handle type(H5Dget_type(set.get()), H5Tclose);
  if (H5Tget_class(type.get()) != type_class<T>()) fail("dataset " + name + " has the wrong type");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) != 1) fail("dataset " + name + " is not 1-D");
  hsize_t count = 0;
  H5Sget_simple_extent_dims(space.get(), &count, nullptr);
  // A damaged size field must not make us allocate petabytes: the file holds at most its size.
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path_, ec);
  if (ec || count > file_bytes) fail("dataset " + name + " claims more values than the file holds");
  std::vector<T> values(count);
  if (count > 0 &&
      H5Dread(set.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail("cannot read dataset " + name + " (checksum mismatch: truncated or corrupted file)");
  return values;
}

template void Writer::attribute<double>(const std::string&, double);
template void Writer::attribute<std::int32_t>(const std::string&, std::int32_t);
template void Writer::attribute<std::uint64_t>(const std::string&, std::uint64_t);
template void Writer::dataset<double>(const std::string&, const std::vector<double>&);
template void Writer::dataset<std::int64_t>(const std::string&, const std::vector<std::int64_t>&);
template void Writer::dataset<std::uint64_t>(const std::string&, const std::vector<std::uint64_t>&);
template double Reader::attribute<double>(const std::string&) const;
template std::int32_t Reader::attribute<std::int32_t>(const std::string&) const;
template std::uint64_t Reader::attribute<std::uint64_t>(const std::string&) const;
template std::vector<double> Reader::dataset<double>(const std::string&) const;
template std::vector<std::int64_t> Reader::dataset<std::int64_t>(const std::string&) const;
template std::vector<std::uint64_t> Reader::dataset<std::uint64_t>(const std::string&) const;

}  // namespace graspmap::hdf5
