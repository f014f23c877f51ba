#pragma once

#include <string>
#include <vector>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// Names of the paper's test objects, generated deterministically in metres:
/// sphere, banana, martini, mug, primitive.
const std::vector<std::string>& builtin_object_names();
bool is_builtin_object(const std::string& name);

/// Generates a built-in object; `resolution` is the number of segments around its circumference
/// (0 = the default, 48). Every object is closed and consistently oriented, with labelled parts:
///  - sphere: radius 4 cm (icosphere)                                 parts: surface
///  - banana: curved, tapered, 18.5 cm long, 3.6 cm thick               parts: body
///  - martini: 17 cm tall, bowl 11 cm wide with a 2 mm wall open to the top
///                                                parts: bowl_outer, bowl_inner, rim, stem, foot
///  - mug: 8 cm diameter, 9.5 cm tall, 5 mm wall, open interior, handle
///                                     parts: outer_wall, inner_wall, rim, bottom, inner_bottom,
///                                     handle
///  - primitive: the paper's Fig. 3 object, a 6 cm cube, a cylinder and a cone along z
///                                                                    parts: cube, cylinder, cone
/// Throws InputError on an unknown name or a resolution outside [8, 512].
TriangleMesh make_builtin_object(const std::string& name, int resolution = 0);

}  // namespace graspmap
