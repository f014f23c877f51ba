#include "arm_options.hpp"

#include "cli_common.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap::cli {

void ArmOptions::add_to(CLI::App& command, const std::string& arm_help) {
  command.add_option("--arm", arm, arm_help);
  command.add_option("--base", base, "base link of the arm chain (URDF arms)");
  command.add_option("--tip", tip, "tip link (flange) of the arm chain (URDF arms)");
}

ArmModel ArmOptions::load() const {
  if (arm == "default") {
    if ((!base.empty() && base != ArmModel::kDefaultBaseLink) ||
        (!tip.empty() && tip != ArmModel::kDefaultTipLink)) {
      throw InputError("--base and --tip choose links of a URDF arm; the default arm is " +
                       std::string(ArmModel::kDefaultBaseLink) + " -> " +
                       std::string(ArmModel::kDefaultTipLink));
    }
    return ArmModel::default_arm();
  }
  if (base.empty() || tip.empty()) throw InputError("a URDF arm needs --base LINK and --tip LINK");
  ArmModel model = ArmModel::load(arm, base, tip);
  // The mesh paths guessed for packages no package.xml names (a simulator's package://meshes/...):
  // kinematics does not read them, but the viewer draws them and the user should know the guess.
  for (const std::string& warning : model.model().warnings()) note("graspmap: warning: " + warning);
  return model;
}

}  // namespace graspmap::cli
