#pragma once

// The small HDF5 layer of the file formats (graspmap::hdf5, a library of its own so that only the
// modules with HDF5 files link HDF5): the capability map (capability module) and the grasp map
// (graspmap module). Every failure becomes a FileError naming the file, HDF5's own error
// printing is silenced, and every user holds one process-wide lock for a whole read or write,
// because Debian's HDF5 is not built thread-safe. The HDF5 C API stays out of this header.

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace graspmap::hdf5 {

/// Held by every user of this layer for the whole of a read or a write.
std::unique_lock<std::mutex> lock();

/// The seal of a graspmap HDF5 file: HDF5 leaves the first kSealBytes (a "user block", which
/// HDF5 readers such as h5py and h5dump skip) to us, and the writer puts there a text block: the
/// format name, its version, the file's size and an FNV-1a 64 of every byte after the block.
/// Readers check it before HDF5 parses anything, because HDF5 itself neither detects damage to
/// most of its structures nor survives all of it (a flipped byte in a B-tree or a global heap can
/// crash it). `head -c 512 file.h5` shows it. Neither function calls HDF5 (no lock() needed).
inline constexpr std::uint64_t kSealBytes = 512;

/// A sealed file format.
struct SealedFormat {
  const char* name;      ///< the seal's first line, e.g. "graspmap grasp map"
  const char* what;      ///< the file in messages, e.g. "grasp map"
  int version;           ///< the version written
  int first_readable;    ///< the oldest version read (the newest is `version`)
  const char* unsealed;  ///< if not null: the problem reported for an HDF5 file with no seal
};

/// Writes the seal of `format` into the user block of `temp`, which a Writer with user_block
/// kSealBytes wrote and closed; `path` names the file in messages.
void write_seal(const SealedFormat& format, const std::filesystem::path& path,
                const std::filesystem::path& temp);

/// FileError unless `path` is a file of `format` whose seal matches its bytes: missing, a
/// directory, empty, another format, a damaged seal, an unreadable version, truncated or
/// extended, or corrupted (checksum mismatch). Returns the file's format version.
int check_seal(const SealedFormat& format, const std::filesystem::path& path);

/// How a string attribute is stored.
enum class Text {
  variable,  ///< variable-length, in HDF5's global heap (h5py reads str): legacy grasp maps only
  fixed,     ///< fixed-length, null-padded, in the attribute itself (h5py reads bytes): no global
             ///< heap, whose lengths HDF5 trusts (a damaged one crashes H5Aread in H5HG_read)
};

/// How a dataset is laid out on disk.
enum class Storage {
  contiguous,   ///< one block
  checksummed,  ///< chunked (at most 64 Ki values a chunk) with Fletcher-32: HDF5 detects damage
};

/// The largest chunk of a Storage::checksummed dataset, in values (512 KiB of doubles).
inline constexpr std::uint64_t kMaxChunkValues = 65536;

/// The strict pre-parser: FileError "the file's HDF5 structure is damaged: WHAT at byte N"
/// unless the HDF5 part of the sealed file `path` (its superblock right after the seal) is built
/// only of what Writer writes, every address and size inside the file: superblock version 0;
/// version-1 object headers (reachable from the root group, with their continuation chunks),
/// every message inside its chunk and the chunks tiled by them, the message count right, no
/// two structures sharing a byte; symbol-table groups (B-tree, local heap and its free list,
/// symbol-table nodes, names inside the heap); datasets of one dataspace (version 1), datatype
/// (little-endian integers, IEEE floats, fixed-length strings), fill value (version 2) and
/// layout message (version 3, contiguous of exactly the data's size, or chunked with
/// Fletcher-32 in chunks of at most kMaxChunkValues values, non-zero and within the dataset,
/// every chunk of the index inside the file); attribute messages (version 1) whose name,
/// datatype, dataspace and value fit in the message. `strings` Text::variable also lets
/// variable-length strings through (legacy grasp maps, read only when trusted); their global
/// heap is not walked. HDF5 trusts all of this when it decodes a header (docs/RELIABILITY.md),
/// so Reader calls this before H5Fopen. Reads the file itself; calls no HDF5 function.
void check_structure(const std::filesystem::path& path, Text strings);

/// Writes a new file (the temporary of write_file_atomically). Call under lock().
class Writer {
 public:
  /// `path` names the file in messages; `temp` is where it is written. The first `user_block`
  /// bytes (0 or a power of two >= 512) are left to the caller; HDF5 readers skip them.
  Writer(const std::filesystem::path& path, const std::filesystem::path& temp,
         std::uint64_t user_block = 0);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void group(const std::string& name);
  /// A scalar UTF-8 string attribute of the root group, always Text::fixed: no file is written
  /// with strings in the global heap any more (Reader reads them only from legacy files).
  void string_attribute(const std::string& name, const std::string& value);
  /// A scalar numeric attribute (double, float, int32, uint8, uint16, int64, uint64).
  template <class T>
  void attribute(const std::string& name, T value);
  /// A 1-D numeric attribute of `count` values.
  template <class T>
  void array_attribute(const std::string& name, const T* values, std::uint64_t count);
  /// A dataset of shape `dims` (row-major `values`).
  template <class T>
  void dataset(const std::string& name, const std::vector<T>& values,
               const std::vector<std::uint64_t>& dims, Storage storage);
  /// A 1-D dataset.
  template <class T>
  void dataset(const std::string& name, const std::vector<T>& values, Storage storage) {
    dataset(name, values, {values.size()}, storage);
  }
  /// Closes and flushes the file; FileError when that fails.
  void close();

 private:
  [[noreturn]] void fail(const std::string& problem) const;
  std::string path_;
  std::int64_t file_;
};

/// Reads a file, checking type classes and sizes. Call under lock().
class Reader {
 public:
  /// FileError for a missing file, a directory ("is a directory, not a `what`"), a sealed file
  /// whose HDF5 structure is not what Writer writes (check_structure, strings stored as
  /// `strings`), a file that is not HDF5 or cannot be opened.
  Reader(const std::filesystem::path& path, const std::string& what, Text strings);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool has_attribute(const std::string& name) const;
  /// A scalar UTF-8 string attribute stored as `text` (the other storage is refused unread).
  /// Text::variable makes HDF5 read the global heap, trusting its lengths: only for files the
  /// user trusts (a legacy grasp map being upgraded), never for a file from elsewhere.
  std::string string_attribute(const std::string& name, Text text) const;
  /// A scalar attribute whose type class (integer or floating point) is T's.
  template <class T>
  T attribute(const std::string& name) const;
  /// Exactly `count` values of a numeric attribute of any numeric type, converted to T.
  template <class T>
  std::vector<T> numeric_attribute(const std::string& name, std::int64_t count) const;
  /// The whole 1-D dataset (of at most as many values as the file has bytes).
  template <class T>
  std::vector<T> dataset(const std::string& name) const;
  /// The dataset, which must have exactly the shape `dims`.
  template <class T>
  std::vector<T> dataset(const std::string& name, const std::vector<std::uint64_t>& dims) const;
  /// FileError(path, problem).
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  template <class T>
  std::vector<T> read_dataset(const std::string& name,
                              const std::vector<std::uint64_t>* dims) const;
  std::int64_t open_attribute(const std::string& name) const;
  std::string path_;
  std::int64_t file_;
};

}  // namespace graspmap::hdf5
