#pragma once

#include <filesystem>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/reachability_sphere_map.hpp"

namespace graspmap {

/// The format version written by this library; readers refuse any other. Version 2 added the
/// seal (the grasp map's: a 512-byte user block with the format, the size and an FNV-1a 64 of
/// the rest); version 1 files had none and are refused unread (rebuild them).
inline constexpr int kCapabilityFormatVersion = 2;

/// Writes a complete map (the sphere map and its fitted shapes) to an HDF5 file, atomically.
/// The layout is documented in docs/ARCHITECTURE.md (section capability) for h5py users.
void save_capability_file(const std::filesystem::path& path, const ReachabilitySphereMap& spheres,
                          const CapabilityMap& shapes);

/// Writes a partial sphere map as a build checkpoint (same layout, content "checkpoint", no
/// shapes), atomically.
void save_checkpoint(const std::filesystem::path& path, const ReachabilitySphereMap& spheres);

/// Reads the sphere map of a map file (or, with allow_incomplete, of a checkpoint). FileError when
/// the file is missing, unsealed (version 1), its seal does not match its bytes (checked before
/// HDF5 reads it), not HDF5, truncated, of another format or version, inconsistent, or its
/// content hash does not match its data.
ReachabilitySphereMap load_sphere_map(const std::filesystem::path& path,
                                      bool allow_incomplete = false);

/// Reads the capability map (shapes, indices, SFE) of a complete map file, with the same checks.
CapabilityMap load_capability_map(const std::filesystem::path& path);

/// FileError unless `header` (of a loaded map) was made for the arm and solver of `expected`.
void require_same_arm(const std::filesystem::path& path, const MapHeader& header,
                      const OracleDescription& expected);

}  // namespace graspmap
