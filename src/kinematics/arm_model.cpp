#include "graspmap/kinematics/arm_model.hpp"

#include "graspmap/core/error.hpp"

namespace graspmap {
namespace detail {
extern const char* const kDefaultArmUrdf;  // generated from data/arms/iiwa14.urdf
}  // namespace detail

ArmModel ArmModel::load(const std::filesystem::path& urdf_file, std::string_view base_link,
                        std::string_view tip_link) {
  UrdfOptions options;
  options.require_meshes = false;
  auto model = std::make_shared<const KinematicModel>(KinematicModel::load(urdf_file, options));
  return ArmModel(KinematicChain(model, base_link, tip_link));
}

const std::string& ArmModel::default_arm_urdf() {
  static const std::string text(detail::kDefaultArmUrdf);
  return text;
}

ArmModel ArmModel::default_arm() {
  auto model = std::make_shared<const KinematicModel>(KinematicModel::from_urdf_string(
      default_arm_urdf(), "data/arms/iiwa14.urdf (built in)", std::filesystem::path(".")));
  return ArmModel(KinematicChain(model, kDefaultBaseLink, kDefaultTipLink));
}

ArmModel ArmModel::select(const std::string& arm, const std::string& base_link,
                          const std::string& tip_link) {
  if (arm == "default") {
    if ((!base_link.empty() && base_link != kDefaultBaseLink) ||
        (!tip_link.empty() && tip_link != kDefaultTipLink)) {
      throw InputError("--base and --tip choose links of a URDF arm; the default arm is " +
                       std::string(kDefaultBaseLink) + " -> " + std::string(kDefaultTipLink));
    }
    return default_arm();
  }
  if (base_link.empty() || tip_link.empty()) {
    throw InputError("a URDF arm needs --base LINK and --tip LINK");
  }
  return load(arm, base_link, tip_link);
}

ArmModel::ArmModel(const KinematicChain& chain)
    : chain_(std::make_shared<const KinematicChain>(chain)),
      numeric_(std::make_shared<const NumericIkSolver>(chain)) {
  if (SrsIkSolver::analyse(chain, &why_not_analytic_)) {
    analytic_ = std::make_shared<const SrsIkSolver>(chain);
    const SrsGeometry& g = analytic_->geometry();
    reach_center_ = g.base_to_shoulder.translation();
    reach_radius_ = g.upper_arm + g.forearm + g.wrist_to_tip.translation().norm();
  } else {
    reach_radius_ = chain.reach_bound();
  }
}

const IkSolver& ArmModel::solver() const {
  if (analytic_) return *analytic_;
  return *numeric_;
}

}  // namespace graspmap
