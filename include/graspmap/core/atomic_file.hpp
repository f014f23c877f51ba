#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace graspmap {

/// Writes a file atomically: `write` fills a temporary file in the same directory, which is then
/// flushed and renamed over `path`. A crash or an exception leaves either the old file or the new
/// one, never a half-written file. Throws FileError when the target cannot be written.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temp)>& write);

/// Throws the FileError write_file_atomically would throw before writing anything (no name, no
/// such directory, a directory in the way): for commands that check an output before a long run.
void require_writable_target(const std::filesystem::path& path);

/// Convenience: atomically writes `contents` to `path`.
void write_text_atomically(const std::filesystem::path& path, std::string_view contents);

/// The problem of a failed write of a stream, from errno: "write failed: No space left on device
/// (disk full or over the file size limit?)". For the writers inside write_file_atomically.
std::string write_failure();

/// Reads a whole file; FileError when it is missing or unreadable.
std::string read_file(const std::filesystem::path& path);

}  // namespace graspmap
