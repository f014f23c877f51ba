#pragma once

#include <span>

#include "graspmap/wrench/contact.hpp"

namespace graspmap {

/// Conservative force-closure prefilter of Borst, Fischer and Hirzinger (IROS 2003): with inward
/// normals n_i and d = -mean(n_i), a grasp can only be force closure if some contact has
/// angle(n_i, d) < pi/2 + atan(mu). Otherwise every force of every cone has f . d <= 0, so no
/// force along d can be resisted. Returns false only for grasps that cannot be force closure
/// (never rejects a force-closure grasp, for the exact cone and so for any inscribed pyramid).
/// When the normals cancel (d = 0) the test says nothing and keeps the grasp.
bool passes_cone_angle_test(std::span<const Contact> contacts, double mu);

}  // namespace graspmap
