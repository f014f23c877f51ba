#pragma once

#include <stdexcept>
#include <string>

namespace graspmap {

/// Base of every error the library reports. The message is one line, meant for a person.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from outside: a file that is missing, malformed or hostile, or an option out of range.
class InputError : public Error {
 public:
  using Error::Error;
};

/// An input file could not be used; the message names the file and the problem.
class FileError : public InputError {
 public:
  FileError(const std::string& path, const std::string& problem)
      : InputError(path + ": " + problem), path_(path), problem_(problem) {}
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

}  // namespace graspmap
