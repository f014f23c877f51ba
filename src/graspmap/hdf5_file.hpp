#pragma once

// A small RAII layer over the HDF5 C API for the grasp-map file: every failure becomes a
// FileError naming the file, HDF5's own error printing is silenced, and every call holds one lock
// because Debian's HDF5 is not built thread-safe.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace graspmap::hdf5 {

/// Held by every user of this layer for the whole of a read or a write.
std::unique_lock<std::mutex> lock();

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
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports whether closing (which flushes a file) worked.
  bool close();

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Writes a new file (the temporary of write_file_atomically).
class Writer {
 public:
  /// `path` names the file in messages; `temp` is where it is written. The first `user_block`
  /// bytes (0 or a power of two >= 512) are left to the caller; HDF5 readers skip them.
  Writer(const std::filesystem::path& path, const std::filesystem::path& temp,
         hsize_t user_block = 0);
  void group(const std::string& name);
  void string_attribute(const std::string& name, const std::string& value);
  template <class T>
  void attribute(const std::string& name, T value);
  /// A 1-D dataset, chunked with Fletcher-32 checksums so HDF5 itself detects damaged data.
  template <class T>
  void dataset(const std::string& name, const std::vector<T>& values);
  /// Closes and flushes the file; FileError when that fails.
  void close();

 private:
  [[noreturn]] void fail(const std::string& problem) const;
  std::string path_;
  Handle file_;
};

/// Reads a file, checking type classes and sizes.
class Reader {
 public:
  /// FileError for a missing file, a directory, a file that is not HDF5 or cannot be opened.
  explicit Reader(const std::filesystem::path& path);
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  template <class T>
  T attribute(const std::string& name) const;
  /// The whole 1-D dataset; FileError when it is missing, not 1-D or its data cannot be read
  /// (e.g. a Fletcher-32 checksum mismatch).
  template <class T>
  std::vector<T> dataset(const std::string& name) const;
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  Handle open_attribute(const std::string& name) const;
  std::string path_;
  Handle file_;
};

}  // namespace graspmap::hdf5
