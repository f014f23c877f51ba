#include "cli_common.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "plot_page.hpp"

#ifdef GRASPMAP_WITH_MPI
#include "graspmap/distributed/mpi_work_group.hpp"
#endif

namespace graspmap::cli {

CLI::Validator finite_range(double lowest, double highest) {
  std::ostringstream description;
  description << "FLOAT in [" << lowest << " - " << highest << "]";
  return CLI::Validator(
      [lowest, highest](std::string& text) -> std::string {
        double value = 0.0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "not a number: " + text;
        }
        std::ostringstream problem;
        if (used != text.size() || !std::isfinite(value) || value < lowest || value > highest)
          problem << "must be a finite number in [" << lowest << ", " << highest << "], not "
                  << text;
        return problem.str();
      },
      description.str());
}

void ObjectOptions::add_to(CLI::App& command, Given given, const std::string& description) {
  CLI::Option* option = command.add_option(
      given == Given::positional ? "object" : "--object", object,
      description.empty() ? std::string("mesh file (OBJ, STL, PLY, OFF, glTF) or built-in name")
                          : description);
  if (given != Given::optional) option->required();
  command.add_option("--units", units, "units of the mesh file: m, cm or mm")
      ->check(CLI::IsMember({"m", "cm", "mm"}));
  // CLI::PositiveNumber lets NaN through, and NaN then read as "not given": the mesh was
  // loaded unscaled without a word.
  command.add_option("--scale", scale, "factor from the file's units to metres")
      ->check(finite_range(1e-9, 1e9));
  command
      .add_option("--resolution", resolution,
                  "segments around the circumference of a built-in object (8-512)")
      ->check(CLI::Range(8, 512));
}

LoadedMesh ObjectOptions::load() const {
  LoadOptions options;
  if (!units.empty() && scale > 0.0) throw InputError("give either --units or --scale, not both");
  if (!units.empty()) options.scale = unit_scale(units);
  if (scale > 0.0) options.scale = scale;
  LoadedMesh loaded = load_object(object, options, resolution);
  if (loaded.repairs.any())
    note(loaded.source + ": cleaned: " + repairs_to_json(loaded.repairs).dump());
  return loaded;
}

void print_json(const nlohmann::json& value) {
  std::cout << value.dump() << '\n';
  std::cout.flush();
}

void write_json(const std::string& path, const nlohmann::json& value) {
  if (path == "-") {
    print_json(value);
    return;
  }
  write_text_atomically(path, value.dump(2) + "\n");
}

nlohmann::json repairs_to_json(const RepairReport& repairs) {
  return {{"merged_vertices", repairs.merged_vertices},
          {"degenerate_faces", repairs.degenerate_faces},
          {"duplicate_faces", repairs.duplicate_faces},
          {"unreferenced_vertices", repairs.unreferenced_vertices}};
}

nlohmann::json setup_steps_to_json(const std::vector<SetupStepCost>& steps) {
  nlohmann::json list = nlohmann::json::array();
  for (const SetupStepCost& step : steps)
    list.push_back({{"step", step.name},
                    {"seconds", step.seconds},
                    {"cpu_seconds", step.cpu_seconds},
                    {"rss_mb", step.rss_mb},
                    {"peak_rss_mb", step.peak_rss_mb}});
  return list;
}

void note(const std::string& message) {
  std::cerr << message << '\n';
}

namespace {

std::unique_ptr<WorkGroup>& work_group_instance() {
  static std::unique_ptr<WorkGroup> group;
  return group;
}

std::atomic<bool> g_stop_requested{false};
extern "C" void request_stop(int) {
  g_stop_requested = true;
}

}  // namespace

WorkGroup& work_group() {
  std::unique_ptr<WorkGroup>& group = work_group_instance();
  if (!group) {
#ifdef GRASPMAP_WITH_MPI
    if (launched_by_mpi()) group = std::make_unique<MpiWorkGroup>();
#endif
    if (!group) group = std::make_unique<SingleProcess>();
  }
  return *group;
}

void end_job_after_failure([[maybe_unused]] int code) {
#ifdef GRASPMAP_WITH_MPI
  auto* mpi = dynamic_cast<MpiWorkGroup*>(work_group_instance().get());
  if (mpi != nullptr && mpi->size() > 1) {
    std::cerr.flush();
    mpi->abort(code);
  }
#endif
}

bool stop_signalled() {
  return g_stop_requested.load();
}

StopOnSignal::StopOnSignal() {
  g_stop_requested = false;
  previous_int_ = std::signal(SIGINT, request_stop);
  previous_term_ = std::signal(SIGTERM, request_stop);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const auto values = pose_to_xyz_quat(pose);
  return {{"position", {values[0], values[1], values[2]}},
          {"quaternion_xyzw", {values[3], values[4], values[5], values[6]}}};
}

namespace {
const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "unknown";
}
}  // namespace

nlohmann::json chain_joints_json(const KinematicChain& chain) {
  nlohmann::json joints = nlohmann::json::array();
  const auto names = chain.variable_names();
  for (int i = 0; i < chain.dof(); ++i)
    joints.push_back({{"name", names[static_cast<std::size_t>(i)]},
                      {"type", joint_type_name(chain.variable_type(i))},
                      {"lower", number_or_null(chain.lower()[i])},
                      {"upper", number_or_null(chain.upper()[i])}});
  return joints;
}

void add_quality_convention_options(CLI::App& command, std::string& gws, std::string& ows) {
  command
      .add_option("--gws", gws,
                  "grasp wrench space: l1 (normal forces sum to at most 1) or linf (each at "
                  "most 1)")
      ->check(CLI::IsMember({"l1", "linf"}))
      ->capture_default_str();
  command
      .add_option("--ows", ows,
                  "object wrench space: cone (friction-cone disturbances) or normal (normal "
                  "forces only)")
      ->check(CLI::IsMember({"cone", "normal"}))
      ->capture_default_str();
}

template <class Count>
CLI::Option* add_threads_option(CLI::App& command, Count& threads, const std::string& help,
                                Threads lowest) {
  return command.add_option("--threads", threads, help)
      ->check(CLI::Range(lowest == Threads::at_least_one ? 1 : 0, kMaxThreads))
      ->capture_default_str();
}
template CLI::Option* add_threads_option(CLI::App&, int&, const std::string&, Threads);
template CLI::Option* add_threads_option(CLI::App&, std::vector<int>&, const std::string&, Threads);

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& help) {
  return command.add_option("--seed", seed, help)->capture_default_str();
}

void refuse_negative_unsigned_values(CLI::App& app) {
  static const CLI::Validator not_negative(
      [](const std::string& value) {
        const auto first = value.find_first_not_of(" \t");
        return first != std::string::npos && value[first] == '-'
                   ? "must not be negative (" + value + ")"
                   : std::string();
      },
      "");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("UINT", 0) == 0) option->check(not_negative);
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; }))
    refuse_negative_unsigned_values(*command);
}

CLI::Option* add_out_option(CLI::App& command, std::string& out, const std::string& help) {
  return command.add_option("--out", out, help);
}

namespace {
std::string& remembered_command_line() {
  static std::string line;
  return line;
}

// `argument` as a POSIX shell reads it back: bare when it holds only safe characters.
std::string shell_quoted(const std::string& argument) {
  const bool bare = !argument.empty() && argument.find_first_not_of(
                                             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                             "0123456789_-+=./:,@%") == std::string::npos;
  if (bare) return argument;
  std::string quoted = "'";
  for (char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
}  // namespace

void remember_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string argument =
        i == 0 ? std::filesystem::path(argv[0]).filename().string() : std::string(argv[i]);
    line += (i ? " " : "") + shell_quoted(argument);
  }
  remembered_command_line() = line;
}

const std::string& command_line() {
  return remembered_command_line();
}

void PlotOption::add_to(CLI::App& command, const std::string& help) {
  command.add_option("--plot", path, help);
}

void PlotOption::check_target() const {
  if (!path.empty()) require_writable_target(path);
}

void PlotOption::write(const PlotPage& page) const {
  if (!path.empty()) write_plot_page(path, page, PlotProvenance::now(command_line()));
}

CLI::Option* add_objects_option(CLI::App& command, std::vector<std::string>& objects,
                                const std::string& help) {
  return command.add_option("--objects", objects, help)->capture_default_str();
}

CLI::Option* add_hand_option(CLI::App& command, std::string& hand) {
  return command.add_option("--hand", hand, "default, allegro or a hand descriptor (JSON file)")
      ->capture_default_str();
}

}  // namespace graspmap::cli
