#pragma once

// The viewer page: one self-contained HTML file (three.js r111 inlined, geometry as base64
// typed arrays in a JSON block), opened from disk with no server and no network.

#include <filesystem>
#include <string>

#include "viewer_content.hpp"

namespace graspmap {

/// Whether this build embedded three.js (else viewer_html throws).
bool viewer_available();

/// The page's data block (what the page's script reads): the object as "vertices" (float32
/// x,y,z, metres) and "faces" (uint32 triples), each attribute's per-face float32 values and
/// finite range, the grasps sorted by quality (highest first; ties by attempt) each with its
/// hand mesh, contacts and normals, mu, and the stats object. Binary arrays are base64 of
/// little-endian typed arrays. InputError when an attribute has not one value per face, the
/// chosen attribute does not exist, or attributes are given without an object.
nlohmann::json viewer_data(const ViewerContent& content);

/// The whole page. FileError-free: InputError as viewer_data, Error when three.js is missing
/// from this build (the message says how to get it).
std::string viewer_html(const ViewerContent& content);

/// viewer_html written atomically to `path`.
void write_viewer_page(const std::filesystem::path& path, const ViewerContent& content);

}  // namespace graspmap
