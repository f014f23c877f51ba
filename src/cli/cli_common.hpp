#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include "graspmap/core/setup_profile.hpp"
#include "graspmap/core/work_group.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap {
struct PlotPage;
}

namespace graspmap::cli {

/// Options that choose and scale an object: --object plus --units/--scale/--resolution.
struct ObjectOptions {
  /// How the object is given: a positional argument, a required --object or an optional one.
  enum class Given { positional, required, optional };

  std::string object;
  std::string units;
  double scale = 0.0;  ///< 0 = not given
  int resolution = 0;
  /// Adds the options to `command`; `description` (if not empty) replaces the object's help.
  void add_to(CLI::App& command, Given given, const std::string& description = "");
  /// Loads the object (built-in or file) and reports repairs on stderr.
  LoadedMesh load() const;
};

/// Thrown by a command to end with a specific exit status after it has reported why.
struct ExitStatus {
  int code;
};

/// Like CLI::Range for floating-point options, but refuses NaN and infinities too (CLI::Range
/// lets NaN through: every comparison with it is false).
CLI::Validator finite_range(double lowest, double highest);

/// Writes one JSON value as a line on stdout.
void print_json(const nlohmann::json& value);

/// Writes JSON to `path` atomically, or to stdout when path is "-".
void write_json(const std::string& path, const nlohmann::json& value);

/// The "repairs" object of object info and of load reports.
nlohmann::json repairs_to_json(const RepairReport& repairs);

/// The set-up steps of plan --stats: [{"step", "seconds", "cpu_seconds",
/// "rss_mb", "peak_rss_mb"}].
nlohmann::json setup_steps_to_json(const std::vector<SetupStepCost>& steps);

/// A finite number, or null (JSON has no infinity: unlimited joints).
nlohmann::json number_or_null(double value);

/// {"position": [x, y, z], "quaternion_xyzw": [qx, qy, qz, qw]}.
nlohmann::json pose_json(const Eigen::Isometry3d& pose);

/// The chain's variables: [{"name", "type", "lower", "upper"}] (null for no limit).
nlohmann::json chain_joints_json(const KinematicChain& chain);

/// The largest --threads any command accepts.
inline constexpr int kMaxThreads = 1024;

/// How a command counts threads: 0 = all cores allowed, or at least one.
enum class Threads { all_cores_allowed, at_least_one };

/// --threads T, checked to lie in [0 or 1, kMaxThreads]: the one definition every command uses.
/// `Count` is int, or std::vector<int> for a list of thread counts (each checked).
template <class Count>
CLI::Option* add_threads_option(CLI::App& command, Count& threads, const std::string& help,
                                Threads lowest = Threads::all_cores_allowed);

/// --seed S (an unsigned 64-bit integer; the same seed gives the same output).
CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed,
                             const std::string& help = "random seed");

/// Gives every unsigned option of `app` and its subcommands (type UINT) a check that refuses
/// a negative value: CLI11 would wrap `--seed -1` or `--export-count -1` around to a huge
/// number. Called once, after every command is registered.
void refuse_negative_unsigned_values(CLI::App& app);

/// --out FILE.
CLI::Option* add_out_option(CLI::App& command, std::string& out, const std::string& help);

/// The command line main() was called with, each argument quoted for a shell where needed:
/// pages record the command that made their numbers.
void remember_command_line(int argc, const char* const* argv);
const std::string& command_line();

/// --plot FILE.html: a plot page of the command's results (src/viewer's plot pages).
struct PlotOption {
  std::string path;
  void add_to(CLI::App& command, const std::string& help);
  /// Before a long run: the FileError the write would throw (no such directory ...), if any.
  void check_target() const;
  /// Writes `page` atomically when --plot was given, with command_line() and the current time.
  void write(const PlotPage& page) const;
};

/// --objects NAME|FILE...: defaulting to the paper's objects, the library's built-in objects
/// (builtin_object_names) the paper's tables use.
CLI::Option* add_objects_option(CLI::App& command, std::vector<std::string>& objects,
                                const std::string& help);

/// --hand: a shipped hand ("default", "allegro") or a hand descriptor file.
CLI::Option* add_hand_option(CLI::App& command, std::string& hand);

/// --gws l1|linf and --ows cone|normal, the quality measure's conventions (README), for every
/// command that computes a quality; the values are checked here and parsed by parse_gws and
/// parse_ows_forces.
void add_quality_convention_options(CLI::App& command, std::string& gws, std::string& ows);

/// A message for a person on stderr.
void note(const std::string& message);

/// The processes `map build` and `capmap build` share their work with: the ranks of the MPI
/// job when an MPI launcher (mpirun, srun) started graspmap and it was built with GRASPMAP_MPI,
/// else this process alone. MPI is initialised on the first call, never in a plain run.
WorkGroup& work_group();
/// After this rank failed: ends the whole MPI job with `code` (the other ranks would wait for
/// it forever). Does nothing in a plain run or when MPI was never initialised.
void end_job_after_failure(int code);

/// True once SIGINT or SIGTERM arrived while a StopOnSignal was alive.
bool stop_signalled();

/// Turns Ctrl-C and SIGTERM into a request to stop (stop_signalled) while it lives, so a long
/// build can write a last checkpoint; restores the previous handlers when it goes.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

/// The whole command line of `graspmap`: --version, every command (register_*_command) and
/// refuse_negative_unsigned_values; main() and the option parser's fuzz target share it.
void configure_app(CLI::App& app);

// Each module's subcommands are registered by one function, defined in its own file.
void register_object_commands(CLI::App& app);
void register_quality_command(CLI::App& app);
void register_plan_command(CLI::App& app);
void register_bench_commands(CLI::App& app);
/// bench table2 and bench sweep, added to the `bench` subcommand by register_bench_commands.
void register_bench_reachability_commands(CLI::App& bench);
void register_capmap_commands(CLI::App& app);
void register_map_commands(CLI::App& app);
void register_arm_commands(CLI::App& app);
void register_hand_commands(CLI::App& app);
void register_view_command(CLI::App& app);

}  // namespace graspmap::cli
