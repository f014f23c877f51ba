// graspmap hand info | export: check a hand descriptor before planning with it.
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/hand/hand_diagnostics.hpp"
#include "graspmap/hand/scene_export.hpp"

namespace graspmap::cli {

namespace {

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

struct HandInfoArgs {
  std::string hand = "default";
  int postures = 512;
  double mu = 0.5;
};

void hand_info(const HandInfoArgs& args) {
  const auto hand = HandModel::load_named(args.hand);
  nlohmann::json fingers = nlohmann::json::array();
  for (std::size_t f = 0; f < hand->num_fingers(); ++f) {
    const Finger& finger = hand->fingers()[f];
    fingers.push_back({{"name", finger.name},
                       {"tip_link", finger.chain.tip_link()},
                       {"thumb", finger.thumb},
                       {"dof", finger.chain.dof()},
                       {"joints", chain_joints_json(finger.chain)},
                       {"tip",
                        {{"center", vector_json(finger.tip.center)},
                         {"radius", finger.tip.radius},
                         {"pointing", vector_json(finger.tip.pointing)}}},
                       {"reach_center", vector_json(hand->reach_center(f))},
                       {"reach_radius", hand->reach_radius(f)}});
  }
  const double span = hand->max_contact_span();

  HandDiagnosticsOptions options;
  options.postures_per_finger = args.postures;
  options.mu = args.mu;
  const HandDiagnostics diagnostics = diagnose_hand(*hand, options);
  nlohmann::json oppositions = nlohmann::json::array();
  for (const FingerOpposition& o : diagnostics.oppositions)
    oppositions.push_back({{"finger", hand->fingers()[o.finger].name},
                           {"partner", hand->fingers()[o.partner].name},
                           {"opposes", o.opposes},
                           {"min_width", o.min_width},
                           {"max_width", o.max_width},
                           {"best_angle_deg", o.best_angle * 180.0 / std::numbers::pi}});
  for (const std::string& warning : diagnostics.warnings) note("graspmap: warning: " + warning);

  print_json(
      {{"name", hand->name()},
       {"descriptor", hand->descriptor_path().string()},
       {"palm_link", hand->model().links()[hand->palm_link()].name},
       {"geometry", hand->geometry_source() == HandGeometrySource::Visual ? "visual" : "collision"},
       {"links", hand->model().links().size()},
       {"dof", hand->total_finger_dof()},
       {"mount_in_palm", pose_json(hand->mount_in_palm())},
       {"fingers", fingers},
       {"max_span_bound", span},
       {"fingerprint", hex16(hand->fingerprint())},
       {"oppositions", oppositions},
       {"warnings", diagnostics.warnings}});
}

struct HandExportArgs {
  std::string hand = "default";
  std::string posture = "middle";
  std::string out;
};

void hand_export(const HandExportArgs& args) {
  const auto hand = HandModel::load_named(args.hand);
  const TriangleMesh written = export_hand(args.out, *hand, named_posture(*hand, args.posture));
  print_json({{"file", args.out},
              {"posture", args.posture},
              {"parts", written.part_names()},
              {"faces", written.num_faces()}});
}

}  // namespace

void register_hand_commands(CLI::App& app) {
  CLI::App* hand =
      app.add_subcommand("hand", "hand models: check a descriptor (info) and look at it (export)");
  hand->require_subcommand(1);

  auto info_args = std::make_shared<HandInfoArgs>();
  CLI::App* info = hand->add_subcommand(
      "info",
      "the hand's fingers, joints, fingertip geometry and span, and whether each finger can "
      "pinch against the thumb (JSON; problems also as warnings on stderr)");
  add_hand_option(*info, info_args->hand);
  info->add_option("--postures", info_args->postures, "postures sampled per finger")
      ->check(CLI::Range(1, 20000))
      ->capture_default_str();
  info->add_option("--mu", info_args->mu, "friction coefficient of the pinch test")
      ->check(finite_range(1e-6, 100.0))
      ->capture_default_str();
  info->callback([info_args] { hand_info(*info_args); });

  auto export_args = std::make_shared<HandExportArgs>();
  CLI::App* exporter = hand->add_subcommand(
      "export",
      "write the hand in a posture as PLY: links grey, each fingertip's contact sphere and "
      "push direction red");
  add_hand_option(*exporter, export_args->hand);
  exporter->add_option("--posture", export_args->posture, "zero, middle, lower or upper")
      ->check(CLI::IsMember({"zero", "middle", "lower", "upper"}))
      ->capture_default_str();
  add_out_option(*exporter, export_args->out, "the PLY file to write")->required();
  exporter->callback([export_args] { hand_export(*export_args); });
}

}  // namespace graspmap::cli
