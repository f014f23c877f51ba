#pragma once

#include <filesystem>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// Version of the grasp-map HDF5 layout this build writes; it reads versions 1 (before the `gws`
/// and `ows` attributes: read as "l1" and "cone") to this one. 2: `gws` and `ows`. 3:
/// `runs/grasps` and `runs/learning` (read as 0 and false from older files). 4: the `sampler_*`
/// attributes of a tuned map (`map tune`; none in older files). 5: every string attribute
/// fixed-length (null-padded, in the attribute itself; h5py reads bytes) instead of
/// variable-length in HDF5's global heap, whose lengths HDF5 trusts: a file crafted behind a
/// valid seal crashed it there (docs/RELIABILITY.md, grasp_map_sealed).
inline constexpr int kGraspMapFormatVersion = 5;

/// The first version with fixed-length strings. load_grasp_map reads only these; older files
/// (legacy) are read by load_trusted_grasp_map and upgrade_grasp_map, for files the user trusts.
inline constexpr int kFirstFixedTextGraspMapVersion = 5;

/// Writes the map as HDF5, atomically (a crash leaves the old file or the new one).
///
/// Layout (h5py: `f = h5py.File(path)`): a 512-byte HDF5 user block holds a text seal (format
/// name, `format_version`, file size and an FNV-1a 64 hash of every later byte) that loading
/// checks before HDF5 parses the file; HDF5 readers skip it. Root attributes `format` = "graspmap
/// grasp map", `format_version` (int32), `mesh_hash` (uint64, TriangleMesh::content_hash),
/// `num_faces`, `hand_name`, `hand_fingerprint` (uint64), `mu`, `friction_edges` (int32), `metric`,
/// `gws` ("l1" or "linf"), `ows` ("cone" or "normal"), `grasps`, `candidates`, `attempts` (uint64),
/// `quality_scale` (2^32), and for a tuned map (GraspMap::tuned_sampler)
/// `sampler_theta_max_quality`, `sampler_theta_frequency`, `sampler_theta_mean_quality`,
/// `sampler_floor`, `sampler_min_perplexity` (float64), `sampler_frequency_feature` ("absolute" or
/// "per-area"), `sampler_smoothing_rings` (int32) and `sampler_min_support_perplexity` (float64;
/// absent in maps tuned before it, read as 0); datasets `runs/seed`, `runs/attempts`,
/// `runs/grasps` and `runs/learning` (uint64, one per run; learning 1 for a `plan --learn` run,
/// else 0) and, one value per face, `faces/frequency`, `faces/candidates` (uint64),
/// `faces/min_quality`, `faces/max_quality`, `faces/mean_quality` (float64) and
/// `faces/quality_sum_fixed` (int64; the exact sum of round(quality * 2^32)). Per-face datasets
/// carry Fletcher-32 checksums. Every string attribute is a fixed-length, null-padded UTF-8
/// string (numpy bytes in h5py: `f.attrs["hand_name"].decode()`).
void save_grasp_map(const GraspMap& map, const std::filesystem::path& path);

/// Reads a map; FileError (naming the file) when it is missing, not a grasp map, of a format
/// version it does not read, truncated, corrupted or inconsistent. A legacy file (version 1-4:
/// variable-length strings) is refused before HDF5 parses it, with a message naming
/// `graspmap map upgrade`; a string attribute not fixed-length is refused unread.
GraspMap load_grasp_map(const std::filesystem::path& path);

/// Reads a map of any version this build reads (1 to kGraspMapFormatVersion), legacy files
/// included, whose variable-length strings HDF5 reads through its global heap trusting the
/// lengths it finds there: a file crafted behind a valid seal can crash the process. Only for a
/// file the user trusts (a map of their own); everything else is checked as load_grasp_map.
GraspMap load_trusted_grasp_map(const std::filesystem::path& path);

/// The format version of the grasp-map file at `path`, from its seal (checked whole; HDF5 parses
/// nothing): FileError as load_grasp_map for a missing, damaged or unreadable file.
int grasp_map_file_version(const std::filesystem::path& path);

/// Reads the map the user trusts at `from` (load_trusted_grasp_map) and writes it at `to` in
/// the current version, atomically (`to` may be `from`: a crash leaves the old file or the new
/// one). Returns the version `from` had. The map is the same: every per-face statistic, run and
/// parameter is copied exactly.
int upgrade_grasp_map(const std::filesystem::path& from, const std::filesystem::path& to);

/// Reads a map and checks that it belongs to `mesh` (FileError otherwise).
GraspMap load_grasp_map(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace graspmap
