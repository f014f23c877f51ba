// graspmap.Hand and graspmap.Arm: the kinematic models, forward and inverse kinematics.
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/kinematics/ik_solver.hpp"

namespace graspmap::python {

namespace {

using HandPtr = std::shared_ptr<HandModel>;

std::vector<std::string> finger_joint_names(const HandModel& hand) {
  std::vector<std::string> names;
  for (const Finger& finger : hand.fingers())
    for (const std::string& name : finger.chain.variable_names()) names.push_back(name);
  return names;
}

py::array_t<double> limits(const HandModel& hand, bool upper) {
  std::vector<double> values;
  for (const Finger& finger : hand.fingers()) {
    const JointVector& bound = upper ? finger.chain.upper() : finger.chain.lower();
    for (int i = 0; i < finger.chain.dof(); ++i) values.push_back(bound[i]);
  }
  return copy_array(values.data(), {static_cast<py::ssize_t>(values.size())});
}

// The finger joints from a dict by name or a flat array in joints order.
std::vector<double> finger_joints(const HandModel& hand, const py::handle& joints) {
  const std::vector<std::string> names = finger_joint_names(hand);
  std::vector<double> values(names.size(), 0.0);
  if (py::isinstance<py::dict>(joints)) {
    const py::dict given = py::reinterpret_borrow<py::dict>(joints);
    for (const auto& item : given) {
      const std::string name = py::str(item.first).cast<std::string>();
      const auto at = std::find(names.begin(), names.end(), name);
      if (at == names.end())
        throw py::value_error("the hand " + hand.name() + " has no finger joint " + name);
      values[static_cast<std::size_t>(at - names.begin())] = item.second.cast<double>();
    }
  } else {
    const auto array =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(joints);
    if (!array || array.ndim() != 1 || static_cast<std::size_t>(array.shape(0)) != names.size())
      throw py::value_error("joints must be a dict by joint name or an array of " +
                            std::to_string(names.size()) + " values (Hand.joints order)");
    std::copy(array.data(), array.data() + names.size(), values.begin());
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) throw py::value_error("joint " + names[i] + " is not finite");
  return values;
}

JointVector joint_vector(const KinematicChain& chain, const py::handle& q) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(q);
  if (!array || array.ndim() != 1 || array.shape(0) != chain.dof())
    throw py::value_error("q must hold the arm's " + std::to_string(chain.dof()) + " joint values");
  JointVector v(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) v[i] = array.data()[i];
  if (!v.allFinite()) throw py::value_error("q has a non-finite value");
  return v;
}

struct Arm {
  std::shared_ptr<const ArmModel> model;
};

}  // namespace

std::shared_ptr<const HandModel> hand_from_python(const py::handle& hand) {
  if (py::isinstance<py::str>(hand)) return HandModel::load_named(hand.cast<std::string>());
  if (py::hasattr(hand, "__fspath__"))
    return HandModel::load_named(py::str(hand.attr("__fspath__")()).cast<std::string>());
  try {
    return hand.cast<HandPtr>();
  } catch (const py::cast_error&) {
    throw py::type_error(
        "hand must be a graspmap.Hand, a shipped hand's name or a descriptor path");
  }
}

ArmModel load_arm(const std::string& arm, const std::string& base, const std::string& tip) {
  if (arm == "default") {
    if ((!base.empty() && base != ArmModel::kDefaultBaseLink) ||
        (!tip.empty() && tip != ArmModel::kDefaultTipLink))
      throw py::value_error("base and tip choose links of a URDF arm; the default arm is " +
                            std::string(ArmModel::kDefaultBaseLink) + " -> " +
                            std::string(ArmModel::kDefaultTipLink));
    return ArmModel::default_arm();
  }
  if (base.empty() || tip.empty()) throw py::value_error("a URDF arm needs base=LINK and tip=LINK");
  return ArmModel::load(arm, base, tip);
}

void bind_hand_arm(py::module_& m) {
  py::class_<HandModel, HandPtr>(m, "Hand", R"doc(
A robotic hand: fingers (kinematic chains from the palm to each fingertip) and joint limits.
Load one with ``Hand.load("default" | "allegro" | descriptor_path)``.
)doc")
      .def_static(
          "load",
          [](const std::string& name) {
            return std::const_pointer_cast<HandModel>(HandModel::load_named(name));
          },
          py::arg("name"), "A shipped hand (\"default\", \"allegro\") or a hand descriptor file.")
      .def_property_readonly("name", &HandModel::name)
      .def_property_readonly(
          "fingers",
          [](const HandModel& hand) {
            std::vector<std::string> names;
            for (const Finger& finger : hand.fingers()) names.push_back(finger.name);
            return names;
          },
          "finger names, in contact order")
      .def_property_readonly("joints", &finger_joint_names,
                             "finger joint names, finger by finger in chain order")
      .def_property_readonly(
          "lower", [](const HandModel& hand) { return limits(hand, false); },
          "lower joint limits (radians or metres; -inf for a continuous joint), joints order")
      .def_property_readonly(
          "upper", [](const HandModel& hand) { return limits(hand, true); }, "upper joint limits")
      .def_property_readonly("dof", &HandModel::total_finger_dof)
      .def(
          "forward",
          [](const HandModel& hand, const py::object& joints, const py::object& palm_pose) {
            const std::vector<double> values = finger_joints(hand, joints);
            const Eigen::Isometry3d palm = palm_pose.is_none()
                                               ? Eigen::Isometry3d::Identity()
                                               : pose_from_python(palm_pose, "palm_pose");
            py::dict poses;
            std::vector<Eigen::Isometry3d> frames;
            std::size_t next = 0;
            for (const Finger& finger : hand.fingers()) {
              JointVector q(finger.chain.dof());
              for (int i = 0; i < finger.chain.dof(); ++i) q[i] = values[next++];
              finger.chain.forward_links(q, frames);
              for (std::size_t k = 0; k < frames.size(); ++k)
                poses[py::str(finger.chain.path_links()[k])] = matrix_array(palm * frames[k]);
            }
            return poses;
          },
          py::arg("joints"), py::arg("palm_pose") = py::none(),
          "Link poses (4 x 4, by link name) of the finger chains for the finger joints (a dict "
          "by name, missing joints 0, or an array in joints order), in the palm frame or, with "
          "palm_pose, in the frame the palm pose is given in (a Grasp's palm_pose: the object's).")
      .def("__repr__", [](const HandModel& hand) {
        return "<graspmap.Hand " + hand.name() + ", " + std::to_string(hand.num_fingers()) +
               " fingers>";
      });

  py::class_<Arm>(m, "Arm", R"doc(
A robot arm's kinematic chain: ``Arm("default")`` (the shipped KUKA LBR iiwa 14) or
``Arm(urdf_path, base=LINK, tip=LINK)``, with forward and inverse kinematics.
)doc")
      .def(py::init([](const std::string& arm, const std::string& base, const std::string& tip) {
             return Arm{std::make_shared<const ArmModel>(load_arm(arm, base, tip))};
           }),
           py::arg("arm") = "default", py::arg("base") = "", py::arg("tip") = "")
      .def_property_readonly("joints",
                             [](const Arm& a) { return a.model->chain().variable_names(); })
      .def_property_readonly("dof", [](const Arm& a) { return a.model->chain().dof(); })
      .def_property_readonly("lower",
                             [](const Arm& a) {
                               const JointVector& v = a.model->chain().lower();
                               return copy_array(v.data(), {v.size()});
                             })
      .def_property_readonly("upper",
                             [](const Arm& a) {
                               const JointVector& v = a.model->chain().upper();
                               return copy_array(v.data(), {v.size()});
                             })
      .def_property_readonly(
          "solver", [](const Arm& a) { return std::string(a.model->solver().name()); },
          "the IK solver used: analytic when the chain allows it")
      .def(
          "fk",
          [](const Arm& a, const py::object& q) {
            return matrix_array(a.model->chain().forward(joint_vector(a.model->chain(), q)));
          },
          py::arg("q"), "The tip (flange) frame in the base frame, 4 x 4.")
      .def(
          "ik",
          [](const Arm& a, const py::object& pose, const py::object& seed) -> py::object {
            const Eigen::Isometry3d target = pose_from_python(pose, "pose");
            std::optional<JointVector> start;
            if (!seed.is_none()) start = joint_vector(a.model->chain(), seed);
            IkScratch scratch;
            const auto q = a.model->solver().solve(target, scratch, start ? &*start : nullptr);
            if (!q) return py::none();
            return copy_array(q->data(), {q->size()});
          },
          py::arg("pose"), py::arg("seed") = py::none(),
          "Joint angles whose tip frame is pose (4 x 4 or [x, y, z, qx, qy, qz, qw], base "
          "frame) within the limits, or None when out of reach. seed: the preferred solution.");
}

}  // namespace graspmap::python
