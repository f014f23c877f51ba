#include "graspmap/hand/clearance_proxies.hpp"

#include <algorithm>
#include <cmath>

#include "graspmap/mesh/mesh_io.hpp"
#include "link_geometry.hpp"

namespace graspmap {

namespace {

/// Sphere centres and radius covering a box of `size` centred at the shape origin.
void cover_box(const Eigen::Vector3d& size, const Eigen::Vector3d& center,
               std::vector<std::pair<Eigen::Vector3d, double>>& spheres) {
  const double radius = 0.5 * size.minCoeff();
  if (!(radius > 0.0)) return;
  int steps[3];
  for (int k = 0; k < 3; ++k)
    steps[k] = std::max(1, static_cast<int>(std::ceil((size[k] - 2.0 * radius) / radius)) + 1);
  for (int i = 0; i < steps[0]; ++i)
    for (int j = 0; j < steps[1]; ++j)
      for (int l = 0; l < steps[2]; ++l) {
        Eigen::Vector3d p = center;
        const int index[3] = {i, j, l};
        for (int k = 0; k < 3; ++k) {
          const double span = size[k] - 2.0 * radius;
          if (steps[k] > 1) p[k] += -0.5 * span + span * index[k] / (steps[k] - 1);
        }
        spheres.emplace_back(p, radius);
      }
}

/// Spheres (in the shape frame) covering one link shape.
std::vector<std::pair<Eigen::Vector3d, double>> cover(const LinkShape& shape) {
  std::vector<std::pair<Eigen::Vector3d, double>> spheres;
  switch (shape.kind) {
    case LinkShape::Kind::Sphere:
      spheres.emplace_back(Eigen::Vector3d::Zero(), shape.radius);
      break;
    case LinkShape::Kind::Cylinder: {
      if (!(shape.radius > 0.0)) break;
      const int n = std::max(2, static_cast<int>(std::ceil(shape.length / shape.radius)) + 1);
      for (int i = 0; i < n; ++i)
        spheres.emplace_back(Eigen::Vector3d(0, 0, shape.length * (i / double(n - 1) - 0.5)),
                             shape.radius);
      break;
    }
    case LinkShape::Kind::Box:
      cover_box(shape.box_size, Eigen::Vector3d::Zero(), spheres);
      break;
    case LinkShape::Kind::Mesh: {
      const LoadedMesh loaded = load_mesh(shape.mesh_file);
      Eigen::AlignedBox3d box;
      for (const auto& v : loaded.mesh.vertices()) box.extend(v.cwiseProduct(shape.mesh_scale));
      if (!box.isEmpty()) cover_box(box.sizes(), box.center(), spheres);
      break;
    }
  }
  return spheres;
}

}  // namespace

std::vector<ClearanceProxy> clearance_proxies(const HandModel& hand) {
  const KinematicModel& model = hand.model();
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  std::vector<Eigen::Isometry3d> frames;
  model.link_frames(zero, frames);
  const Eigen::Isometry3d root_to_palm = frames[hand.palm_link()].inverse();

  std::vector<ClearanceProxy> proxies;
  for (std::size_t link = 0; link < model.links().size(); ++link) {
    const std::string& name = model.links()[link].name;
    int finger = -1;
    std::size_t path_link = 0;
    for (std::size_t f = 0; f < hand.num_fingers() && finger < 0; ++f) {
      const auto& path = hand.fingers()[f].chain.path_links();
      const auto found = std::find(path.begin() + 1, path.end(), name);  // [0] is the palm
      if (found != path.end()) {
        finger = static_cast<int>(f);
        path_link = static_cast<std::size_t>(found - path.begin());
      }
    }
    const bool tip_link =
        finger >= 0 && path_link + 1 == hand.fingers()[finger].chain.path_links().size();
    for (const LinkShape& shape : hand_detail::link_shapes(hand, link))
      for (const auto& [local, radius] : cover(shape)) {
        ClearanceProxy proxy;
        proxy.finger = finger;
        proxy.path_link = path_link;
        proxy.radius = radius;
        proxy.center = shape.origin * local;
        if (finger < 0) proxy.center = root_to_palm * (frames[link] * proxy.center);
        if (tip_link) {
          const FingertipGeometry& tip = hand.fingers()[finger].tip;
          if ((proxy.center - tip.center).norm() < tip.radius + radius) continue;
        }
        proxies.push_back(proxy);
      }
  }
  return proxies;
}

}  // namespace graspmap
