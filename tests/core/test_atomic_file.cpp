#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndReadsBack) {
  const fs::path dir = test::temp_dir("atomic");
  write_text_atomically(dir / "a.txt", "hello\n");
  EXPECT_EQ(read_file(dir / "a.txt"), "hello\n");
  write_text_atomically(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
}

TEST(AtomicFile, FailedWriteLeavesOldFileAndNoTemporary) {
  const fs::path dir = test::temp_dir("atomic");
  write_text_atomically(dir / "a.txt", "old");
  EXPECT_THROW(write_file_atomically(dir / "a.txt",
                                     [](const fs::path& temp) {
                                       write_text_atomically(temp, "partial");
                                       throw std::runtime_error("crash while writing");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "a.txt"), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "the temporary file was removed";
}

TEST(AtomicFile, ClearErrors) {
  const fs::path dir = test::temp_dir("atomic");
  EXPECT_THROW(write_text_atomically(dir / "missing-dir" / "a.txt", "x"), FileError);
  EXPECT_THROW(write_text_atomically(dir, "x"), FileError);
  EXPECT_THROW(read_file(dir / "nope.txt"), FileError);
  EXPECT_THROW(read_file(dir), FileError);
}

/// The files of `dir`, by name.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  return names;
}

// Two processes write the same path at once, 100 times each, while this one reads it: every read
// sees one writer's whole file (rename replaces it in one step) and no temporary is left.
TEST(AtomicFile, ConcurrentWritersNeverExposeAPartialFile) {
  const fs::path dir = test::temp_dir("atomic-concurrent");
  const fs::path path = dir / "shared.txt";
  const std::string a(256 * 1024, 'a'), b(256 * 1024, 'b');
  write_text_atomically(path, a);
  std::vector<pid_t> writers;
  for (const std::string* content : {&a, &b}) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int i = 0; i < 100; ++i) write_text_atomically(path, *content);
      ::_exit(0);
    }
    writers.push_back(pid);
  }
  std::size_t reads = 0, partial = 0;
  int running = 2;
  while (running > 0) {
    const std::string seen = read_file(path);
    ++reads;
    partial += seen != a && seen != b;
    running = 0;
    for (const pid_t pid : writers) running += ::waitpid(pid, nullptr, WNOHANG) == 0;
  }
  for (const pid_t pid : writers) ::waitpid(pid, nullptr, 0);
  EXPECT_EQ(partial, 0u) << "of " << reads << " reads";
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"shared.txt"});
}

// A disk that fills during the write, simulated by a file size limit (ulimit -f): a clear error,
// the old file intact, no temporary left. In a child process, so the limit stays there.
TEST(AtomicFile, FileSizeLimitFailsCleanly) {
  const fs::path dir = test::temp_dir("atomic-full");
  const fs::path path = dir / "out.txt";
  write_text_atomically(path, "old");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // as the CLI does: EFBIG instead of a kill
    const rlimit limit{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_text_atomically(path, std::string(1024 * 1024, 'x'));
      ::_exit(1);  // written past the limit
    } catch (const FileError& e) {
      const std::string message = e.what();
      ::_exit(message.find("write failed: File too large") == std::string::npos ? 2 : 0);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error, 2: an unclear message";
  EXPECT_EQ(read_file(path), "old");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.txt"});
}

// Tests run as root, whom file modes do not stop: /sys refuses new files even to root, and a
// file where the folder should be refuses them to everyone.
TEST(AtomicFile, UnwritableFoldersFailClearly) {
  try {
    write_text_atomically("/sys/graspmap-test-output.txt", "x");
    ADD_FAILURE() << "wrote into /sys";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
  }
  const fs::path dir = test::temp_dir("atomic-notdir");
  write_text_atomically(dir / "plain.txt", "x");
  try {
    write_text_atomically(dir / "plain.txt" / "out.txt", "x");
    ADD_FAILURE() << "wrote below a file";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.txt' is not a directory"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspmap
