#include "contacts_json.hpp"

#include <cmath>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/wrench/surface_contact.hpp"

namespace graspmap {

namespace {

std::string where(const std::string& path, std::size_t grasp) {
  return path + ": grasp " + std::to_string(grasp);
}

Eigen::Vector3d read_vector(const nlohmann::json& value, const std::string& context) {
  if (!value.is_array() || value.size() != 3)
    throw InputError(context + " is not an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!value[k].is_number()) throw InputError(context + " is not an array of 3 numbers");
    v[k] = value[k].get<double>();
    if (!std::isfinite(v[k])) throw InputError(context + " has a non-finite coordinate");
  }
  return v;
}

}  // namespace

std::vector<std::vector<Contact>> read_contact_grasps(const std::filesystem::path& file,
                                                      const TriangleMesh& mesh, double scale) {
  const std::string path = file.string();
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {  // syntax errors and number overflow
    throw FileError(path, "malformed JSON: " + printable(e.what()));  // it quotes the bytes
  }
  if (!document.is_object() || !document.contains("grasps") || !document["grasps"].is_array())
    throw FileError(path, "expected an object {\"grasps\": [...]}");
  const SurfaceLocator locator(mesh);
  std::vector<std::vector<Contact>> grasps;
  for (std::size_t g = 0; g < document["grasps"].size(); ++g) {
    const nlohmann::json& grasp = document["grasps"][g];
    if (!grasp.is_object() || !grasp.contains("points") || !grasp["points"].is_array())
      throw InputError(where(path, g) + ": expected an object with \"points\": [[x,y,z], ...]");
    const nlohmann::json& points = grasp["points"];
    // An empty grasp printed a quality line as if it had been evaluated.
    if (points.empty()) throw InputError(where(path, g) + ": \"points\" is empty");
    const bool has_normals = grasp.contains("normals");
    if (has_normals && (!grasp["normals"].is_array() || grasp["normals"].size() != points.size()))
      throw InputError(where(path, g) +
                       ": \"normals\" must be an array with one normal per point (" +
                       std::to_string(points.size()) + " points)");
    std::vector<Contact> contacts;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string context = where(path, g) + ", point " + std::to_string(i);
      const Eigen::Vector3d p = scale * read_vector(points[i], context);
      std::optional<Eigen::Vector3d> normal;
      if (has_normals)
        normal = read_vector(grasp["normals"][i], where(path, g) + ", normal " + std::to_string(i));
      contacts.push_back(surface_contact(locator, p, normal, context));
    }
    grasps.push_back(std::move(contacts));
  }
  return grasps;
}

}  // namespace graspmap
