#pragma once

// Independent re-verification of planned grasps: every check here takes a different code path
// from the planner's stage that produced the value.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/grasp_planner.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap::test {

/// Generalised winding number of a closed mesh at p (Van Oosterom and Strackee's solid angle):
/// 1 inside, 0 outside.
inline double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double total = 0.0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.corner(f, 0) - p, b = mesh.corner(f, 1) - p,
                          c = mesh.corner(f, 2) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

/// Points on the surface of a link shape, in the shape's link frame.
inline std::vector<Eigen::Vector3d> shape_surface_points(const LinkShape& shape) {
  std::vector<Eigen::Vector3d> points;
  constexpr int kSteps = 8;
  switch (shape.kind) {
    case LinkShape::Kind::Box:
      for (int i = 0; i <= kSteps; ++i)
        for (int j = 0; j <= kSteps; ++j)
          for (int axis = 0; axis < 3; ++axis)
            for (int side : {-1, 1}) {
              Eigen::Vector3d u;
              u[axis] = side;
              u[(axis + 1) % 3] = 2.0 * i / kSteps - 1.0;
              u[(axis + 2) % 3] = 2.0 * j / kSteps - 1.0;
              points.push_back(shape.origin *
                               Eigen::Vector3d(0.5 * shape.box_size.cwiseProduct(u)));
            }
      break;
    case LinkShape::Kind::Cylinder:
      for (int i = 0; i <= kSteps; ++i)
        for (int j = 0; j < 2 * kSteps; ++j) {
          const double phi = std::numbers::pi * j / kSteps;
          const double z = shape.length * (static_cast<double>(i) / kSteps - 0.5);
          points.push_back(shape.origin * Eigen::Vector3d(shape.radius * std::cos(phi),
                                                          shape.radius * std::sin(phi), z));
          for (double end : {-0.5, 0.5})
            points.push_back(shape.origin *
                             Eigen::Vector3d((shape.radius * i / kSteps) * std::cos(phi),
                                             (shape.radius * i / kSteps) * std::sin(phi),
                                             end * shape.length));
        }
      break;
    case LinkShape::Kind::Sphere:
      for (int i = 0; i <= kSteps; ++i)
        for (int j = 0; j < 2 * kSteps; ++j) {
          const double theta = std::numbers::pi * i / kSteps, phi = std::numbers::pi * j / kSteps;
          points.push_back(
              shape.origin *
              Eigen::Vector3d(shape.radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                             std::sin(theta) * std::sin(phi),
                                                             std::cos(theta))));
        }
      break;
    case LinkShape::Kind::Mesh: {
      const LoadedMesh mesh = load_mesh(shape.mesh_file);
      for (const auto& v : mesh.mesh.vertices())
        points.push_back(shape.origin * Eigen::Vector3d(v.cwiseProduct(shape.mesh_scale)));
      break;
    }
  }
  return points;
}

/// The Qhull backend with the planner's own OWS (the OWS is a model input, not a result): the
/// reference the planner's fast quality is checked against.
inline QualityEvaluator reference_evaluator(const PlanningContext& context) {
  QualityOptions options;
  options.friction = context.setup.friction;
  options.gws = context.setup.gws;
  options.backend = QualityBackend::Qhull;
  options.metrics.ows = true;
  options.prefilter = false;
  return QualityEvaluator(context.evaluator->reference(), options,
                          context.evaluator->object_wrench_space());
}

/// Whether `p` (link frame) lies inside a primitive link shape by more than `depth`; meshes are
/// not judged (false).
inline bool inside_shape(const LinkShape& shape, const Eigen::Vector3d& p, double depth) {
  const Eigen::Vector3d q = shape.origin.inverse() * p;
  switch (shape.kind) {
    case LinkShape::Kind::Sphere:
      return q.norm() < shape.radius - depth;
    case LinkShape::Kind::Cylinder:
      return q.head<2>().norm() < shape.radius - depth &&
             std::abs(q.z()) < 0.5 * shape.length - depth;
    case LinkShape::Kind::Box:
      return (q.cwiseAbs() - 0.5 * shape.box_size).maxCoeff() < -depth;
    case LinkShape::Kind::Mesh:
      return false;
  }
  return false;
}

struct VerificationOptions {
  double mu = 0.5;
  int edges = 8;
  double position_tolerance = 0.002;
  double patch_radius_factor = 1.0;  ///< the collision stage's excused contact patch
  bool check_collision = true;
  /// No surface point of one finger's link shapes deeper than 0.5 mm inside another finger's
  /// (primitive shapes: spheres, cylinders, boxes; the planner's check is FCL's).
  bool check_fingers_apart = false;
};

/// Re-verifies one grasp: contacts on the surface; force closure and quality by the reference
/// (Qhull) backend; fingertips on their contacts and pads within the friction cone by the hand
/// model's tree forward kinematics (not the chains the configurator used); joint limits; no link
/// surface point inside the object (winding number) outside the fingertip patches.
inline void verify_grasp(const Grasp& grasp, const TriangleMesh& mesh, const HandModel& hand,
                         const QualityEvaluator& reference, const SurfaceLocator& locator,
                         const VerificationOptions& options) {
  ASSERT_EQ(grasp.contacts.size(), hand.num_fingers());
  for (const Contact& contact : grasp.contacts) {
    EXPECT_LT(locator.closest(contact.point).distance, 1e-9);
    EXPECT_LT((contact.normal - mesh.normal(contact.face)).norm(), 1e-12);
  }
  QualityWorkspace workspace;
  const QualityResult exact = reference.evaluate(grasp.contacts, workspace);
  EXPECT_TRUE(exact.force_closure);
  EXPECT_NEAR(exact.ows, grasp.quality, 1e-6 * std::max(1.0, std::abs(exact.ows)));
  EXPECT_LE(grasp.robust_quality, grasp.quality + 1e-12);
  EXPECT_GT(grasp.robust_quality, 0.0);

  Eigen::VectorXd positions;
  grasp.hand.model_positions(hand, positions);
  const KinematicModel& model = hand.model();
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    if (!joint.movable()) continue;
    EXPECT_GE(positions[static_cast<Eigen::Index>(j)], joint.lower - 1e-9) << joint.name;
    EXPECT_LE(positions[static_cast<Eigen::Index>(j)], joint.upper + 1e-9) << joint.name;
  }
  std::vector<Eigen::Isometry3d> frames;
  model.link_frames(positions, frames);
  const Eigen::Isometry3d root_in_object =
      grasp.hand.palm_in_object * frames[hand.palm_link()].inverse();
  std::vector<Eigen::Vector3d> patch_centers;
  std::vector<double> patch_radii;
  std::vector<std::size_t> tip_links;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
    const Finger& finger = hand.fingers()[f];
    const std::size_t tip_link = model.link_index(finger.chain.tip_link());
    const Eigen::Isometry3d tip = root_in_object * frames[tip_link];
    const Eigen::Vector3d center = tip * finger.tip.center;
    const Contact& contact = grasp.contacts[f];
    const Eigen::Vector3d touching = center - finger.tip.radius * contact.normal;
    EXPECT_LE((touching - contact.point).norm(), options.position_tolerance + 1e-9)
        << "finger " << finger.name;
    const Eigen::Vector3d pointing = (tip.linear() * finger.tip.pointing).normalized();
    const double angle = std::acos(std::clamp(pointing.dot(-contact.normal), -1.0, 1.0));
    EXPECT_LE(angle, std::atan(options.mu) + 1e-6) << "finger " << finger.name;
    patch_centers.push_back(contact.point);
    patch_radii.push_back(options.patch_radius_factor * finger.tip.radius);
    tip_links.push_back(tip_link);
  }
  if (options.check_fingers_apart) {
    std::vector<int> owner(model.links().size(), -1);
    for (std::size_t f = 0; f < hand.num_fingers(); ++f) {
      const std::vector<std::string>& path = hand.fingers()[f].chain.path_links();
      for (std::size_t i = 1; i < path.size(); ++i)
        owner[model.link_index(path[i])] = static_cast<int>(f);
    }
    auto shapes_of = [&](std::size_t l) -> const std::vector<LinkShape>& {
      const Link& link = model.links()[l];
      return hand.geometry_source() == HandGeometrySource::Visual ? link.visual : link.collision;
    };
    for (std::size_t a = 0; a < model.links().size(); ++a)
      for (std::size_t b = 0; b < model.links().size(); ++b) {
        if (owner[a] < 0 || owner[b] < 0 || owner[a] == owner[b]) continue;
        const Eigen::Isometry3d a_in_b = frames[b].inverse() * frames[a];
        for (const LinkShape& shape : shapes_of(a))
          for (const Eigen::Vector3d& local : shape_surface_points(shape))
            for (const LinkShape& other : shapes_of(b))
              EXPECT_FALSE(inside_shape(other, a_in_b * local, 5e-4))
                  << "link " << model.links()[a].name << " inside link " << model.links()[b].name;
      }
  }
  if (!options.check_collision) return;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    const auto& shapes =
        hand.geometry_source() == HandGeometrySource::Visual ? link.visual : link.collision;
    const Eigen::Isometry3d link_in_object = root_in_object * frames[l];
    for (const LinkShape& shape : shapes)
      for (const Eigen::Vector3d& local : shape_surface_points(shape)) {
        const Eigen::Vector3d p = link_in_object * local;
        bool excused = false;
        for (std::size_t f = 0; f < tip_links.size(); ++f)
          excused |= tip_links[f] == l && (p - patch_centers[f]).norm() <= patch_radii[f];
        if (excused || mesh.bounds().exteriorDistance(p) > 0.0) continue;
        EXPECT_LT(winding_number(mesh, p), 0.5)
            << "link " << link.name << " point inside the object at " << p.transpose();
      }
  }
}

}  // namespace graspmap::test
