// The graspmap command: a thin layer that parses arguments, calls the library and prints JSON.
#include <csignal>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"

int main(int argc, char** argv) {
  // Over a file size limit (ulimit -f) a write then fails with EFBIG, which the atomic writers
  // report as one line and clean up after, instead of SIGXFSZ killing the command mid-write and
  // leaving the temporary file behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "graspmap: multi-fingered grasp planning with object-specific grasp maps and "
      "capability maps"};
  graspmap::cli::configure_app(app);

  // Every failure is one printable line: messages can quote what a file holds.
  const auto report = [](const char* kind, const char* what) {
    std::cerr << "graspmap: " << kind << ": " << graspmap::printable(what, 2000) << '\n';
  };
  graspmap::cli::remember_command_line(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" of status 0 that print what was asked for; a bad
    // option is a failing command like any other (one line, status 1).
    if (e.get_exit_code() == 0) return app.exit(e);
    report("error", e.what());
    return 1;
  } catch (const graspmap::cli::ExitStatus& status) {
    graspmap::cli::end_job_after_failure(status.code);
    return status.code;
  } catch (const graspmap::Error& e) {
    report("error", e.what());
    graspmap::cli::end_job_after_failure(1);
    return 1;
  } catch (const std::exception& e) {
    report("internal error", e.what());
    graspmap::cli::end_job_after_failure(3);
    return 3;
  }
  return 0;
}
