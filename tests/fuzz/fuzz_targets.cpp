#include "fuzz_targets.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "contacts_json.hpp"
#include "grasp_json.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/text.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_io.hpp"

// LeakSanitizer's suppressions for every binary with the targets (the fuzz campaign, and
// test_fuzz in the ASan build): leaks inside Debian's libraries that graspmap cannot avoid, each
// explained in docs/RELIABILITY.md. Unused without the sanitizers.
//
// HDF5 1.10.8: H5Dopen2 of a dataset whose filter pipeline or external file list message is
// damaged fails inside H5D__layout_oh_read, which does not free the message it had decoded (64
// bytes; HDF5 issue #2602, fixed upstream in 2023 by pull request #2687 and its backports).
// H5Dopen2 returns no handle, so the caller has nothing to free.
//
// HDF5 1.10.8: H5Fopen, H5Dopen2 or H5Oget_info on an object whose header is damaged fail in
// H5O_protect, which does not free the header it had partly decoded into its metadata cache
// (H5O_t, continuation messages: HDF5 issue #2599, pull request #2665, and its kind; fixed
// upstream after 1.10.8). What H5O_protect loads is otherwise freed when the file is closed, so a
// file graspmap failed to close would still be reported by the H5F_t allocated outside it.
//
// The suppressions match only when ASan records whole allocation stacks
// (ASAN_OPTIONS=fast_unwind_on_malloc=0: libhdf5 has no frame pointers, so the fast unwinder stops
// inside it), which graspmap.sh sets for the HDF5 targets and test_fuzz sets for itself.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:H5D__layout_oh_read\nleak:H5O_protect\n";
}

namespace graspmap::fuzz {

namespace fs = std::filesystem;

namespace {

fs::path write_input(const std::string& name, Input input) {
  const fs::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(input.data()),
            static_cast<std::streamsize>(input.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
  return path;
}

// The reader's refusal (graspmap::Error) is the expected outcome for most inputs.
template <class Read>
void refused_or_read(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

template <const char* Extension>
void mesh_target(Input input) {
  const fs::path path = write_input(std::string("input") + Extension, input);
  refused_or_read([&] { load_mesh(path); });
}
constexpr char kObj[] = ".obj";
constexpr char kStl[] = ".stl";
constexpr char kPly[] = ".ply";
constexpr char kOff[] = ".off";
constexpr char kGltf[] = ".gltf";
constexpr char kGlb[] = ".glb";

void urdf_target(Input input) {
  const std::string xml(input.begin(), input.end());
  refused_or_read([&] {
    const auto model = std::make_shared<const KinematicModel>(KinematicModel::from_urdf_string(
        xml, "fuzz.urdf", scratch_dir(), {.require_meshes = false}));
    // The chain from the root to the last link: what the arm and hand models build.
    if (model->links().size() > 1)
      KinematicChain(model, model->links()[model->root_link()].name, model->links().back().name);
  });
}

// The descriptor is read beside a copy of the default hand's URDF, which it names.
void hand_target(Input input) {
  static const fs::path urdf = [] {
    const fs::path copy = scratch_dir() / "hand.urdf";
    fs::copy_file(fs::path(GRASPMAP_SOURCE_DIR) / "data/hands/default/hand.urdf", copy,
                  fs::copy_options::overwrite_existing);
    return copy;
  }();
  const fs::path path = write_input("hand.json", input);
  refused_or_read([&] { HandModel::load(path); });
}

void grasp_map_file_target(Input input) {
  const fs::path path = write_input("map.h5", input);
  refused_or_read([&] { load_grasp_map(path); });
}

/// The input as the bytes after a 512-byte seal of `format_name` and `version` that matches them:
/// what HDF5 parses once the seal passed. (The seal is written out here as its format says,
/// independently of the library's code.)
fs::path sealed_input(const std::string& name, const std::string& format_name, int version,
                      Input input) {
  constexpr std::size_t kSealBytes = 512;
  std::string bytes(kSealBytes, '\0');
  bytes.append(input.begin(), input.end());
  const std::string seal = format_name + "\nformat_version " + std::to_string(version) +
                           "\nbytes " + std::to_string(bytes.size()) + "\nfnv1a64 " +
                           hex16(fnv1a(std::string_view(bytes).substr(kSealBytes))) + "\n";
  bytes.replace(0, seal.size(), seal);
  return write_input(name, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
}

void grasp_map_sealed_target(Input input) {
  const fs::path path =
      sealed_input("sealed.h5", "graspmap grasp map", kGraspMapFormatVersion, input);
  refused_or_read([&] { load_grasp_map(path); });
}

void capability_map_target(Input input) {
  const fs::path path = write_input("capmap.h5", input);
  refused_or_read([&] { load_sphere_map(path, /*allow_incomplete=*/true); });
  refused_or_read([&] { load_capability_map(path); });
}

void capability_map_sealed_target(Input input) {
  const fs::path path =
      sealed_input("sealed_capmap.h5", "graspmap capability map", kCapabilityFormatVersion, input);
  refused_or_read([&] { load_sphere_map(path, /*allow_incomplete=*/true); });
  refused_or_read([&] { load_capability_map(path); });
}

void contacts_target(Input input) {
  static const TriangleMesh sphere = make_builtin_object("sphere", 8);
  const fs::path path = write_input("contacts.json", input);
  refused_or_read([&] { read_contact_grasps(path, sphere, 1.0); });
}

void grasps_jsonl_target(Input input) {
  const fs::path path = write_input("grasps.jsonl", input);
  refused_or_read([&] { read_grasp_records(path); });
}

// One argument per line. Only the parse runs (options, validators, requirements and
// refuse_negative_unsigned_values): the app's parse-complete callback, which CLI11 runs after all
// of that and before any command's callback, ends the parse, so no command plans, builds maps or
// writes files. (Replacing the commands' callbacks instead freed the arguments they own.)
struct ParsedOnly {};

void cli_options_target(Input input) {
  std::vector<std::string> arguments{"graspmap"};
  std::string current;
  for (const std::uint8_t byte : input) {
    if (byte == '\n') {
      arguments.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(byte));
    }
  }
  if (!current.empty()) arguments.push_back(current);
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  CLI::App app{"graspmap"};
  cli::configure_app(app);
  app.parse_complete_callback([] { throw ParsedOnly{}; });
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const ParsedOnly&) {
  } catch (const CLI::Error&) {  // what main() reports as one line (or --help, --version)
  } catch (const Error&) {
  }
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all{
      {"mesh_obj", mesh_target<kObj>},
      {"mesh_stl", mesh_target<kStl>},
      {"mesh_ply", mesh_target<kPly>},
      {"mesh_off", mesh_target<kOff>},
      {"mesh_gltf", mesh_target<kGltf>},
      {"mesh_glb", mesh_target<kGlb>},
      {"urdf", urdf_target},
      {"hand", hand_target},
      {"grasp_map_file", grasp_map_file_target},
      {"grasp_map_sealed", grasp_map_sealed_target},
      {"capability_map", capability_map_target},
      {"capability_map_sealed", capability_map_sealed_target},
      {"contacts", contacts_target},
      {"grasps_jsonl", grasps_jsonl_target},
      {"cli_options", cli_options_target},
  };
  return all;
}

const Target& target(std::string_view name) {
  for (const Target& t : targets())
    if (t.name == name) return t;
  throw std::invalid_argument("no fuzz target '" + std::string(name) + "'");
}

const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("graspmap-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(scratch_dir(), ec);
    });
    return d;
  }();
  return dir;
}

}  // namespace graspmap::fuzz
