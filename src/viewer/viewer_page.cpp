#include "viewer_page.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "base64.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "html_text.hpp"
#include "three_js.hpp"
#include "viewer_app.hpp"

namespace graspmap {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the page decodes typed arrays in the browser's (little-endian) byte order");
static_assert(sizeof(std::array<std::uint8_t, 3>) == 3, "colours are sent as packed RGB");

std::string float32_base64(const std::vector<float>& values) {
  return base64_encode(values.data(), values.size() * sizeof(float));
}

std::string vertices_base64(const std::vector<Eigen::Vector3d>& points) {
  std::vector<float> flat;
  flat.reserve(3 * points.size());
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) flat.push_back(static_cast<float>(p[k]));
  return float32_base64(flat);
}

nlohmann::json mesh_json(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> faces;
  faces.reserve(3 * mesh.num_faces());
  for (const Face& f : mesh.faces()) faces.insert(faces.end(), f.begin(), f.end());
  return {{"vertices", vertices_base64(mesh.vertices())},
          {"faces", base64_encode(faces.data(), faces.size() * sizeof(std::uint32_t))},
          {"num_faces", mesh.num_faces()}};
}

nlohmann::json attribute_json(const ViewerAttribute& attribute) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  std::vector<float> values;
  values.reserve(attribute.values.size());
  for (double v : attribute.values) {
    values.push_back(static_cast<float>(v));
    if (!std::isfinite(v)) continue;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  if (low > high) low = high = 0.0;  // no finite value: a flat scale
  return {
      {"name", attribute.name}, {"values", float32_base64(values)}, {"min", low}, {"max", high}};
}

/// Column-major 4 x 4 per frame, as three.js's Matrix4.fromArray reads each 16 of them.
std::string frames_base64(const std::vector<Eigen::Isometry3d>& frames) {
  std::vector<float> flat;
  flat.reserve(16 * frames.size());
  for (const Eigen::Isometry3d& frame : frames)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) flat.push_back(static_cast<float>(frame.matrix()(r, c)));
  return float32_base64(flat);
}

nlohmann::json grasp_json(const ViewerGrasp& grasp) {
  return {
      {"attempt", grasp.attempt},
      {"quality", grasp.quality},
      {"robust_quality", grasp.robust_quality},
      {"max_fingertip_error", grasp.max_fingertip_error},
      {"fingers", grasp.fingers},
      {"points", vertices_base64(grasp.points)},
      {"normals", vertices_base64(grasp.normals)},
      {"hand", mesh_json(grasp.hand)},
      {"arm_frames", grasp.arm_frames.empty() ? nlohmann::json(nullptr)
                                              : nlohmann::json(frames_base64(grasp.arm_frames))}};
}

/// Per glyph, as typed arrays: its kind (ShapeKind, uint8), centre and axis (float32 x 3),
/// opening angle (float32) and, per colouring, its RGB (uint8 x 3); the page instances a unit
/// shape per kind from them.
nlohmann::json capability_json(const ViewerCapability& capability) {
  const std::size_t count = capability.glyphs.size();
  if (count == 0) throw InputError("the capability map has no glyph to show");
  if (!(capability.radius > 0.0) || !std::isfinite(capability.radius))
    throw InputError("the glyph radius must be finite and positive");
  std::vector<std::uint8_t> kinds;
  std::vector<float> centres, axes, angles;
  kinds.reserve(count);
  centres.reserve(3 * count);
  axes.reserve(3 * count);
  angles.reserve(count);
  for (const GlyphInstance& glyph : capability.glyphs) {
    if (glyph.kind == ShapeKind::empty) throw InputError("a glyph of an empty voxel");
    kinds.push_back(static_cast<std::uint8_t>(glyph.kind));
    for (int k = 0; k < 3; ++k) {
      centres.push_back(static_cast<float>(glyph.centre[k]));
      axes.push_back(static_cast<float>(glyph.axis[k]));
    }
    angles.push_back(static_cast<float>(glyph.angle));
  }
  nlohmann::json colourings = nlohmann::json::array();
  for (const auto& [name, colours] : capability.colourings) {
    if (colours.size() != count)
      throw InputError("the glyph colouring " + name + " has not one colour per glyph");
    colourings.push_back(
        {{"name", name}, {"colours", base64_encode(colours.data(), 3 * colours.size())}});
  }
  return {{"count", count},
          {"radius", capability.radius},
          {"segments", capability.segments},
          {"kinds", base64_encode(kinds.data(), kinds.size())},
          {"centres", float32_base64(centres)},
          {"axes", float32_base64(axes)},
          {"angles", float32_base64(angles)},
          {"colourings", colourings}};
}

/// Column-major 4 x 4, as three.js's Matrix4.fromArray reads it.
nlohmann::json matrix_json(const Eigen::Isometry3d& pose) {
  nlohmann::json m = nlohmann::json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(pose.matrix()(r, c));
  return m;
}

/// The JSON text made safe inside <script>: "<" only occurs inside JSON strings, where \u003c
/// means the same, so no "</script>" or "<!--" can end the block early.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

bool viewer_available() {
  return viewer_detail::have_three_js();
}

nlohmann::json viewer_data(const ViewerContent& content) {
  nlohmann::json data = {{"title", content.title},
                         {"mu", content.mu},
                         {"hand", content.hand_name},
                         {"three_revision", std::string(viewer_detail::three_js_revision())}};
  if (!(content.mu >= 0.0) || !std::isfinite(content.mu))
    throw InputError("the friction coefficient must be finite and at least 0");
  if (!content.attributes.empty() && !content.object)
    throw InputError("per-face attributes need the object they colour");
  data["object"] = content.object ? mesh_json(*content.object) : nlohmann::json(nullptr);
  nlohmann::json attributes = nlohmann::json::array();
  for (const ViewerAttribute& attribute : content.attributes) {
    if (attribute.values.size() != content.object->num_faces())
      throw InputError("the attribute " + attribute.name + " has " +
                       std::to_string(attribute.values.size()) + " values, the object " +
                       std::to_string(content.object->num_faces()) + " faces");
    attributes.push_back(attribute_json(attribute));
  }
  std::size_t shown = 0;
  if (!content.attribute.empty()) {
    const auto at =
        std::find_if(content.attributes.begin(), content.attributes.end(),
                     [&](const ViewerAttribute& a) { return a.name == content.attribute; });
    if (at == content.attributes.end())
      throw InputError("no per-face attribute " + content.attribute + " to show");
    shown = static_cast<std::size_t>(at - content.attributes.begin());
  }
  data["attributes"] = attributes;
  data["attribute"] = shown;
  // Highest quality first; the attempt breaks ties so the order never depends on the input's.
  std::vector<std::size_t> order(content.grasps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const ViewerGrasp& ga = content.grasps[a];
    const ViewerGrasp& gb = content.grasps[b];
    if (ga.quality != gb.quality) return ga.quality > gb.quality;
    return ga.attempt < gb.attempt;
  });
  nlohmann::json grasps = nlohmann::json::array();
  for (std::size_t i : order) grasps.push_back(grasp_json(content.grasps[i]));
  data["grasps"] = grasps;
  data["stats"] = content.stats;
  data["capability"] =
      content.capability ? capability_json(*content.capability) : nlohmann::json(nullptr);
  nlohmann::json arm_links = nlohmann::json::array();
  if (content.arm)
    for (const ViewerArmLink& link : content.arm->links)
      arm_links.push_back(
          {{"name", link.name}, {"path_index", link.path_index}, {"mesh", mesh_json(link.mesh)}});
  data["arm_links"] = arm_links;
  data["object_in_base"] =
      content.object_in_base ? matrix_json(*content.object_in_base) : nlohmann::json(nullptr);
  return data;
}

std::string viewer_html(const ViewerContent& content) {
  if (!viewer_available())
    throw Error(
        "this graspmap was built without three.js, so it cannot write viewer pages: install "
        "Debian's libjs-three (./graspmap.sh deps) and configure the build again, or point "
        "-DGRASPMAP_THREE_JS_DIR at a three.js r111 folder");
  const std::string data = script_safe(viewer_data(content).dump());
  std::string page;
  page.reserve(data.size() + viewer_detail::three_js_core().size() + 200000);
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  page += html_escape(content.title);
  page += "</title>\n<style>\n";
  page += viewer_detail::viewer_css();
  page += "</style>\n</head>\n<body>\n";
  page += viewer_detail::viewer_body();
  page += "<script type=\"application/json\" id=\"graspmap-data\">";
  page += data;
  page += "</script>\n<script>\n";
  page += viewer_detail::three_js_core();
  page += "\n</script>\n<script>\n";
  page += viewer_detail::three_js_orbit_controls();
  page += "\n</script>\n<script>\n";
  page += viewer_detail::viewer_js();
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

void write_viewer_page(const std::filesystem::path& path, const ViewerContent& content) {
  write_text_atomically(path, viewer_html(content));
}

}  // namespace graspmap
