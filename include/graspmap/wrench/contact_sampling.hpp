#pragma once

#include <cstddef>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

/// `count` contacts at area-weighted random surface points, each with its face's outward normal
/// (random grasps for tests, benchmarks and the OWS).
std::vector<Contact> random_contacts(const TriangleMesh& mesh, std::size_t count, Rng& rng);

}  // namespace graspmap
