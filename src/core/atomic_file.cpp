#include "graspmap/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "graspmap/core/error.hpp"

namespace graspmap {

namespace fs = std::filesystem;

namespace {
fs::path temporary_sibling(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  fs::path temp = path;
  temp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return temp;
}

void fsync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

std::string write_failure() {
  const int error = errno;
  return std::string("write failed: ") + (error != 0 ? std::strerror(error) : "unknown error") +
         " (disk full or over the file size limit?)";
}

void require_writable_target(const fs::path& path) {
  if (path.empty()) throw FileError("<empty path>", "no output file name");
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw FileError(path.string(), fs::exists(parent, ec)
                                       ? "'" + parent.string() + "' is not a directory"
                                       : "directory '" + parent.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw FileError(path.string(), "is a directory");
}

void write_file_atomically(const fs::path& path,
                           const std::function<void(const fs::path& temp)>& write) {
  require_writable_target(path);
  std::error_code ec;
  const fs::path temp = temporary_sibling(path);
  try {
    write(temp);
    fsync_path(temp);
    fs::rename(temp, path);
  } catch (const fs::filesystem_error& e) {
    fs::remove(temp, ec);
    throw FileError(path.string(), std::string("cannot write: ") + e.code().message());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

void write_text_atomically(const fs::path& path, std::string_view contents) {
  write_file_atomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path.string(), std::string("cannot write: ") + std::strerror(errno));
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw FileError(path.string(), write_failure());
  });
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path.string(), "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path.string(), "read error");
  return buffer.str();
}

}  // namespace graspmap
