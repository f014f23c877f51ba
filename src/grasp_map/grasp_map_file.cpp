#include "graspmap/grasp_map/grasp_map_file.hpp"

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/hdf5_file.hpp"

namespace graspmap {

namespace {

constexpr const char* kFormatName = "graspmap grasp map";

// The file is sealed (hdf5::check_seal reads the seal before HDF5 parses anything).
// Version 1 had no gws and ows attributes: its qualities are all l1 / cone (the only
// conventions then), so it is still read, with those values.
constexpr int kFirstReadableVersion = 1;
constexpr hdf5::SealedFormat kSeal{kFormatName, "grasp map", kGraspMapFormatVersion,
                                   kFirstReadableVersion, nullptr};
std::string readable_versions() {
  return std::to_string(kFirstReadableVersion) + " to " + std::to_string(kGraspMapFormatVersion);
}

/// How a version stores its strings: versions before 5 in HDF5's global heap, whose lengths
/// HDF5 trusts (a file crafted behind a valid seal crashed H5Aread in H5HG_read).
constexpr hdf5::Text text_of(int version) {
  return version >= kFirstFixedTextGraspMapVersion ? hdf5::Text::fixed : hdf5::Text::variable;
}

/// Which versions a load reads (the seal tells the version before HDF5 parses anything).
enum class Versions {
  fixed_text,  ///< only those with fixed-length strings: any file, trusted or not
  all,         ///< also the legacy ones with variable-length strings: a file the user trusts
};

void check_loadable(const std::filesystem::path& path, int version, Versions versions) {
  if (versions == Versions::all || text_of(version) == hdf5::Text::fixed) return;
  throw FileError(path.string(),
                  "grasp map format version " + std::to_string(version) +
                      " stores its strings variable-length, which HDF5 reads unchecked (a "
                      "crafted file can crash it), so it is not read directly; if you trust the "
                      "file, upgrade it once (nothing of the map changes): graspmap map upgrade " +
                      path.string() + " NEW.h5");
}

/// The map's data as the file lays it out.
struct StoredMap {
  std::uint64_t mesh_hash = 0;
  std::uint64_t num_faces = 0;
  GraspMapParameters parameters;
  std::uint64_t grasps = 0;
  std::uint64_t candidates = 0;
  std::uint64_t attempts = 0;
  std::vector<std::uint64_t> run_seeds;
  std::vector<std::uint64_t> run_attempts;
  std::vector<std::uint64_t> run_grasps;    ///< format 3
  std::vector<std::uint64_t> run_learning;  ///< format 3, 0 or 1
  std::vector<std::uint64_t> frequency;
  std::vector<std::uint64_t> face_candidates;
  std::vector<double> min_quality;
  std::vector<double> max_quality;
  std::vector<std::int64_t> quality_sum_fixed;
  std::optional<GraspMapSamplerOptions> tuned_sampler;
  std::optional<SimplifiedFrom> simplified_from;
};

StoredMap stored_from(const GraspMap& map) {
  StoredMap stored;
  stored.mesh_hash = map.mesh_hash();
  stored.num_faces = map.num_faces();
  stored.parameters = map.parameters();
  stored.grasps = map.grasps();
  stored.candidates = map.candidates();
  stored.attempts = map.attempts();
  for (const GraspMapRun& run : map.runs()) {
    stored.run_seeds.push_back(run.seed);
    stored.run_attempts.push_back(run.attempts);
    stored.run_grasps.push_back(run.grasps);
    stored.run_learning.push_back(run.learning ? 1 : 0);
  }
  stored.frequency = map.frequency();
  stored.face_candidates = map.face_candidates();
  stored.min_quality = map.min_quality();
  stored.max_quality = map.max_quality();
  stored.quality_sum_fixed = map.quality_sum_fixed();
  stored.tuned_sampler = map.tuned_sampler();
  stored.simplified_from = map.simplified_from();
  return stored;
}

void write_map(const StoredMap& stored, const std::vector<double>& mean_quality,
               const std::filesystem::path& path, const std::filesystem::path& temp) {
  constexpr auto kChecksummed = hdf5::Storage::checksummed;
  hdf5::Writer out(path, temp, hdf5::kSealBytes);
  out.string_attribute("format", kFormatName);
  out.attribute<std::int32_t>("format_version", kGraspMapFormatVersion);
  out.attribute<std::uint64_t>("mesh_hash", stored.mesh_hash);
  out.attribute<std::uint64_t>("num_faces", stored.num_faces);
  out.string_attribute("hand_name", stored.parameters.hand_name);
  out.attribute<std::uint64_t>("hand_fingerprint", stored.parameters.hand_fingerprint);
  out.attribute<double>("mu", stored.parameters.mu);
  out.attribute<std::int32_t>("friction_edges", stored.parameters.friction_edges);
  out.string_attribute("metric", stored.parameters.metric);
  out.string_attribute("gws", stored.parameters.gws);
  out.string_attribute("ows", stored.parameters.ows);
  out.attribute<std::uint64_t>("grasps", stored.grasps);
  out.attribute<std::uint64_t>("candidates", stored.candidates);
  out.attribute<std::uint64_t>("attempts", stored.attempts);
  out.attribute<double>("quality_scale", GraspMap::kQualityScale);
  // Only on maps of simplified meshes (optional attributes: readers of the same version that
  // predate them still read the map, and refuse it for the original by its mesh hash).
  if (const auto& original = stored.simplified_from) {
    out.attribute<std::uint64_t>("simplified_from_mesh_hash", original->mesh_hash);
    out.attribute<std::uint64_t>("simplified_from_num_faces", original->num_faces);
  }
  if (const auto& tuned = stored.tuned_sampler) {
    out.attribute<double>("sampler_theta_max_quality", tuned->theta_max_quality);
    out.attribute<double>("sampler_theta_frequency", tuned->theta_frequency);
    out.attribute<double>("sampler_theta_mean_quality", tuned->theta_mean_quality);
    out.string_attribute(
        "sampler_frequency_feature",
        tuned->frequency_feature == FrequencyFeature::PerUnitArea ? "per-area" : "absolute");
    out.attribute<double>("sampler_floor", tuned->floor);
    out.attribute<double>("sampler_min_perplexity", tuned->min_perplexity);
    out.attribute<std::int32_t>("sampler_smoothing_rings", tuned->smoothing_rings);
    // Optional (added within version 5): a tuned map without it was tuned with the bound off.
    out.attribute<double>("sampler_min_support_perplexity", tuned->min_support_perplexity);
  }
  out.group("runs");
  out.dataset("runs/seed", stored.run_seeds, kChecksummed);
  out.dataset("runs/attempts", stored.run_attempts, kChecksummed);
  out.dataset("runs/grasps", stored.run_grasps, kChecksummed);
  out.dataset("runs/learning", stored.run_learning, kChecksummed);
  out.group("faces");
  out.dataset("faces/frequency", stored.frequency, kChecksummed);
  out.dataset("faces/candidates", stored.face_candidates, kChecksummed);
  out.dataset("faces/min_quality", stored.min_quality, kChecksummed);
  out.dataset("faces/max_quality", stored.max_quality, kChecksummed);
  out.dataset("faces/mean_quality", mean_quality, kChecksummed);
  out.dataset("faces/quality_sum_fixed", stored.quality_sum_fixed, kChecksummed);
  out.close();
}

/// Reads the map of a file whose seal says `version` (checked by hdf5::check_seal). A string
/// attribute stored otherwise than the version's way is refused unread.
StoredMap read_map(const hdf5::Reader& in, int version) {
  const hdf5::Text text = text_of(version);
  if (!in.has_attribute("format"))
    in.fail("not a graspmap grasp map (no format attribute; truncated or corrupted file?)");
  const std::string format = in.string_attribute("format", text);
  if (format != kFormatName) in.fail("not a graspmap grasp map (format '" + format + "')");
  const std::int32_t stored_version = in.attribute<std::int32_t>("format_version");
  if (stored_version != version)
    in.fail("grasp map format version " + std::to_string(stored_version) + " behind a seal of " +
            std::to_string(version) + " (this graspmap reads " + readable_versions() + ")");
  StoredMap stored;
  stored.mesh_hash = in.attribute<std::uint64_t>("mesh_hash");
  stored.num_faces = in.attribute<std::uint64_t>("num_faces");
  stored.parameters.hand_name = in.string_attribute("hand_name", text);
  stored.parameters.hand_fingerprint = in.attribute<std::uint64_t>("hand_fingerprint");
  stored.parameters.mu = in.attribute<double>("mu");
  stored.parameters.friction_edges = in.attribute<std::int32_t>("friction_edges");
  stored.parameters.metric = in.string_attribute("metric", text);
  if (version >= 2) {
    stored.parameters.gws = in.string_attribute("gws", text);
    stored.parameters.ows = in.string_attribute("ows", text);
  }
  stored.grasps = in.attribute<std::uint64_t>("grasps");
  stored.candidates = in.attribute<std::uint64_t>("candidates");
  stored.attempts = in.attribute<std::uint64_t>("attempts");
  if (in.attribute<double>("quality_scale") != GraspMap::kQualityScale)
    in.fail("unexpected quality_scale (this graspmap sums qualities in units of 2^-32)");
  if (version >= 4 && in.has_attribute("sampler_theta_max_quality")) {
    GraspMapSamplerOptions tuned;
    tuned.theta_max_quality = in.attribute<double>("sampler_theta_max_quality");
    tuned.theta_frequency = in.attribute<double>("sampler_theta_frequency");
    tuned.theta_mean_quality = in.attribute<double>("sampler_theta_mean_quality");
    const std::string feature = in.string_attribute("sampler_frequency_feature", text);
    if (feature != "absolute" && feature != "per-area")
      in.fail("unknown sampler_frequency_feature '" + feature + "' (absolute or per-area)");
    tuned.frequency_feature =
        feature == "per-area" ? FrequencyFeature::PerUnitArea : FrequencyFeature::Absolute;
    tuned.floor = in.attribute<double>("sampler_floor");
    tuned.min_perplexity = in.attribute<double>("sampler_min_perplexity");
    tuned.smoothing_rings = in.attribute<std::int32_t>("sampler_smoothing_rings");
    tuned.min_support_perplexity = in.has_attribute("sampler_min_support_perplexity")
                                       ? in.attribute<double>("sampler_min_support_perplexity")
                                       : 0.0;
    stored.tuned_sampler = tuned;
  }
  if (in.has_attribute("simplified_from_mesh_hash"))
    stored.simplified_from =
        SimplifiedFrom{in.attribute<std::uint64_t>("simplified_from_mesh_hash"),
                       in.attribute<std::uint64_t>("simplified_from_num_faces")};
  stored.run_seeds = in.dataset<std::uint64_t>("runs/seed");
  stored.run_attempts = in.dataset<std::uint64_t>("runs/attempts");
  if (version >= 3) {
    stored.run_grasps = in.dataset<std::uint64_t>("runs/grasps");
    stored.run_learning = in.dataset<std::uint64_t>("runs/learning");
  } else {
    stored.run_grasps.assign(stored.run_seeds.size(), 0);
    stored.run_learning.assign(stored.run_seeds.size(), 0);
  }
  stored.frequency = in.dataset<std::uint64_t>("faces/frequency");
  stored.face_candidates = in.dataset<std::uint64_t>("faces/candidates");
  stored.min_quality = in.dataset<double>("faces/min_quality");
  stored.max_quality = in.dataset<double>("faces/max_quality");
  stored.quality_sum_fixed = in.dataset<std::int64_t>("faces/quality_sum_fixed");
  return stored;
}

GraspMap map_from(const StoredMap& stored, const hdf5::Reader& in) {
  if (stored.num_faces == 0) in.fail("a grasp map of zero faces");
  // Checked before the map is built, which allocates per-face arrays for num_faces (2^40 made
  // that a bad_alloc, an internal error).
  if (stored.frequency.size() != stored.num_faces)
    in.fail("num_faces is " + std::to_string(stored.num_faces) + " but faces/frequency holds " +
            std::to_string(stored.frequency.size()) + " values");
  // The parameters are compared with the planner's and printed: they must be ones it can have.
  const GraspMapParameters& p = stored.parameters;
  if (!std::isfinite(p.mu) || p.mu < 0.0) in.fail("mu must be a finite number >= 0");
  if (p.friction_edges < 3 || p.friction_edges > 1024)
    in.fail("friction_edges must be within [3, 1024], got " + std::to_string(p.friction_edges));
  if (p.metric != "ows" && p.metric != "epsilon")
    in.fail("unknown metric '" + p.metric + "' (ows or epsilon)");
  if (p.gws != "l1" && p.gws != "linf") in.fail("unknown gws '" + p.gws + "' (l1 or linf)");
  if (p.ows != "cone" && p.ows != "normal") in.fail("unknown ows '" + p.ows + "' (cone or normal)");
  const std::size_t num_runs = stored.run_seeds.size();
  if (stored.run_attempts.size() != num_runs || stored.run_grasps.size() != num_runs ||
      stored.run_learning.size() != num_runs)
    in.fail("runs/seed, runs/attempts, runs/grasps and runs/learning differ in length");
  std::vector<GraspMapRun> runs;
  std::uint64_t attempts = 0, grasps = 0;
  for (std::size_t i = 0; i < num_runs; ++i) {
    if (stored.run_learning[i] > 1) in.fail("runs/learning holds a value other than 0 and 1");
    runs.push_back({stored.run_seeds[i], stored.run_attempts[i], stored.run_grasps[i],
                    stored.run_learning[i] == 1});
    attempts += stored.run_attempts[i];
    grasps += stored.run_grasps[i];
  }
  if (attempts != stored.attempts) in.fail("attempts differ from the sum over the runs");
  // Not equal: runs read from files before format 3 count 0 grasps.
  if (grasps > stored.grasps) in.fail("the runs hold more grasps than the map");
  try {
    GraspMap map(stored.num_faces, stored.mesh_hash, stored.parameters);
    map.restore(stored.grasps, stored.candidates, std::move(runs), stored.frequency,
                stored.face_candidates, stored.min_quality, stored.max_quality,
                stored.quality_sum_fixed);
    map.set_tuned_sampler(stored.tuned_sampler);
    if (const auto& original = stored.simplified_from) {
      if (original->num_faces <= stored.num_faces)
        in.fail("simplified_from_num_faces must exceed num_faces (a simplified copy has fewer)");
      map.set_simplified_from(original);
    }
    return map;
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    in.fail(std::string("inconsistent grasp map: ") + e.what());
  }
}

}  // namespace

void save_grasp_map(const GraspMap& map, const std::filesystem::path& path) {
  if (map.num_faces() == 0) throw InputError("cannot save an empty grasp map");
  const StoredMap stored = stored_from(map);
  const std::vector<double> mean_quality = map.mean_quality();
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    {
      const auto held = hdf5::lock();
      write_map(stored, mean_quality, path, temp);
    }
    hdf5::write_seal(kSeal, path, temp);
  });
}

namespace {

/// The map of `path`, whose format version goes to `read_version` when given.
GraspMap load(const std::filesystem::path& path, Versions versions, int* read_version = nullptr) {
  const int version = hdf5::check_seal(kSeal, path);
  if (read_version) *read_version = version;
  check_loadable(path, version, versions);
  const auto held = hdf5::lock();
  const hdf5::Reader in(path, "grasp map", text_of(version));
  return map_from(read_map(in, version), in);
}

}  // namespace

GraspMap load_grasp_map(const std::filesystem::path& path) {
  return load(path, Versions::fixed_text);
}

GraspMap load_trusted_grasp_map(const std::filesystem::path& path) {
  return load(path, Versions::all);
}

int grasp_map_file_version(const std::filesystem::path& path) {
  return hdf5::check_seal(kSeal, path);
}

int upgrade_grasp_map(const std::filesystem::path& from, const std::filesystem::path& to) {
  int version = 0;
  save_grasp_map(load(from, Versions::all, &version), to);
  return version;
}

GraspMap load_grasp_map(const std::filesystem::path& path, const TriangleMesh& mesh) {
  GraspMap map = load_grasp_map(path);
  try {
    map.check_mesh(mesh);
  } catch (const InputError& e) {
    throw FileError(path.string(), e.what());
  }
  return map;
}

}  // namespace graspmap
