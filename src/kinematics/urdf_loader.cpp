// KinematicModel's URDF loader: parsing with urdfdom (and the checks made on the XML before it
// runs), mesh resolution and the conversion into the model's links and joints. The model's own
// queries are in kinematic_model.cpp.
#include "graspmap/kinematics/kinematic_model.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include <map>
#include <set>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "graspmap/core/error.hpp"
#include "graspmap/core/text.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// Collects urdfdom's console_bridge messages while one parse runs, so that the FileError can
/// carry urdfdom's own explanation instead of it going to stderr. console_bridge's handler is
/// process-global, hence the mutex.
class UrdfdomMessageCapture : public console_bridge::OutputHandler {
 public:
  UrdfdomMessageCapture() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~UrdfdomMessageCapture() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomMessageCapture(const UrdfdomMessageCapture&) = delete;
  UrdfdomMessageCapture& operator=(const UrdfdomMessageCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    }
  }
  const std::string& errors() const { return errors_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string errors_;
};

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

// Physical ranges: finite values beyond these are typing or unit errors (a 1e300 m box, a
// joint limit of 1e300 rad) that would silently break the collision checks and the samplers.
/// Largest size or offset of a robot part (m): far beyond any arm or hand.
constexpr double kLargestLength = 100.0;
/// Largest magnitude of a revolute joint limit (rad): sixteen turns; an unlimited joint is
/// type "continuous".
constexpr double kLargestAngle = 100.0;
/// Largest magnitude of a mesh scale factor (1000 turns kilometres into metres).
constexpr double kLargestScale = 1e3;
/// Largest magnitude of a mimic multiplier.
constexpr double kLargestMultiplier = 1e3;

bool within(const Eigen::Vector3d& v, double largest) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= largest;
}

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// The name in a package.xml (<name>...</name>), or empty.
std::string package_xml_name(const fs::path& package_xml) {
  std::ifstream in(package_xml);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const auto open = s.find("<name>");
  if (open == std::string::npos) return {};
  const auto begin = open + 6;
  const auto close = s.find("</name>", begin);
  if (close == std::string::npos) return {};
  std::string name = s.substr(begin, close - begin);
  const auto first = name.find_first_not_of(" \t\r\n");
  const auto last = name.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : name.substr(first, last - first + 1);
}

bool is_package_folder(const fs::path& folder, const std::string& package) {
  std::error_code ec;
  const fs::path package_xml = folder / "package.xml";
  if (fs::is_regular_file(package_xml, ec)) {
    const std::string declared = package_xml_name(package_xml);
    if (declared == package) return true;
    if (!declared.empty()) return false;
  }
  return folder.filename() == package &&
         (fs::is_regular_file(package_xml, ec) || fs::is_regular_file(folder / "manifest.xml", ec));
}

std::optional<fs::path> find_package_folder(const fs::path& start, const std::string& package) {
  std::error_code ec;
  fs::path folder = fs::absolute(start, ec);
  while (true) {
    if (is_package_folder(folder, package)) return folder;
    if (is_package_folder(folder / package, package)) return folder / package;
    if (!folder.has_parent_path() || folder.parent_path() == folder) return std::nullopt;
    folder = folder.parent_path();
  }
}

/// The folder F/package of the first file F/package/rest for F the URDF's folder or one of its
/// parents: where a mesh of `package://package/rest` is when no package.xml names the package,
/// as in URDFs exported by simulators that write `package://meshes/...` beside a meshes/ folder.
std::optional<fs::path> guess_package_folder(const fs::path& start, const std::string& package,
                                             const std::string& rest) {
  std::error_code ec;
  fs::path folder = fs::absolute(start, ec);
  while (true) {
    if (fs::is_regular_file(folder / package / rest, ec))
      return (folder / package).lexically_normal();
    if (!folder.has_parent_path() || folder.parent_path() == folder) return std::nullopt;
    folder = folder.parent_path();
  }
}

class MeshResolver {
 public:
  MeshResolver(std::string source, fs::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  fs::path resolve(const std::string& uri, const std::string& link) {
    constexpr std::string_view kPackage = "package://";
    constexpr std::string_view kFile = "file://";
    if (uri.rfind(kPackage, 0) == 0) {
      const std::string rest = uri.substr(kPackage.size());
      const auto slash = rest.find('/');
      if (slash == std::string::npos || slash == 0) {
        throw FileError(source_, "link '" + link + "': malformed mesh URI '" + uri + "'");
      }
      const std::string package = rest.substr(0, slash);
      if (const auto folder = find_package_folder(base_dir_, package)) {
        return (*folder / rest.substr(slash + 1)).lexically_normal();
      }
      const auto guessed = guess_package_folder(base_dir_, package, rest.substr(slash + 1));
      if (!guessed) {
        throw FileError(source_, "link '" + link + "': cannot resolve '" + uri +
                                     "': no package.xml or manifest.xml of package '" + package +
                                     "' found in or above " + base_dir_.string() + ", and no " +
                                     rest + " in or above it");
      }
      const fs::path guess = (*guessed / rest.substr(slash + 1)).lexically_normal();
      // One warning per package: a URDF has a mesh or two per link.
      if (guessed_packages_.insert(package).second) {
        warnings_.push_back("no package.xml names package '" + package + "': '" + uri +
                            "' resolved to " + guess.string() +
                            " (package:// paths of that package taken relative to " +
                            guessed->string() + ")");
      }
      return guess;
    }
    if (uri.rfind(kFile, 0) == 0) return fs::path(uri.substr(kFile.size())).lexically_normal();
    const fs::path path(uri);
    return (path.is_absolute() ? path : base_dir_ / path).lexically_normal();
  }

  std::vector<std::string>& warnings() { return warnings_; }

 private:
  std::string source_;
  fs::path base_dir_;
  std::set<std::string> guessed_packages_;
  std::vector<std::string> warnings_;
};

/// A <collision> or <visual> element (`what` names it in errors).
template <class Element>
LinkShape convert_shape(const Element& element, const char* what, const std::string& link,
                        MeshResolver& resolver, const std::string& source,
                        const UrdfOptions& options) {
  LinkShape shape;
  shape.origin = to_isometry(element.origin);
  if (!within(shape.origin.translation(), kLargestLength)) {
    throw FileError(source, "link '" + link + "': " + what + " origin is more than " +
                                number(kLargestLength) + " m away (wrong units?)");
  }
  const urdf::Geometry* geometry = element.geometry.get();
  if (geometry == nullptr) {
    throw FileError(source, "link '" + link + "': " + what + " without geometry");
  }
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      shape.kind = LinkShape::Kind::Box;
      shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      if (!finite(shape.box_size) || (shape.box_size.array() < 0).any()) {
        throw FileError(source, "link '" + link + "': box with a negative or invalid size");
      }
      if (!within(shape.box_size, kLargestLength)) {
        throw FileError(source, "link '" + link + "': box larger than " + number(kLargestLength) +
                                    " m (wrong units?)");
      }
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      shape.kind = LinkShape::Kind::Cylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      if (!(shape.radius >= 0) || !(shape.length >= 0)) {
        throw FileError(source, "link '" + link + "': cylinder with a negative or invalid size");
      }
      if (shape.radius > kLargestLength || shape.length > kLargestLength) {
        throw FileError(source, "link '" + link + "': cylinder larger than " +
                                    number(kLargestLength) + " m (wrong units?)");
      }
      break;
    }
    case urdf::Geometry::SPHERE: {
      shape.kind = LinkShape::Kind::Sphere;
      shape.radius = static_cast<const urdf::Sphere&>(*geometry).radius;
      if (!(shape.radius >= 0)) {
        throw FileError(source, "link '" + link + "': sphere with a negative or invalid radius");
      }
      if (shape.radius > kLargestLength) {
        throw FileError(source, "link '" + link + "': sphere larger than " +
                                    number(kLargestLength) + " m (wrong units?)");
      }
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      shape.kind = LinkShape::Kind::Mesh;
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      // A zero scale flattens the link's geometry to nothing the collision check can hit.
      // (Negative factors mirror a mesh, which some hand descriptions use for the left hand.)
      if (!finite(shape.mesh_scale) || (shape.mesh_scale.array() == 0.0).any()) {
        throw FileError(source, "link '" + link + "': " + what + " mesh scale must be finite and " +
                                    "non-zero on every axis");
      }
      if (!within(shape.mesh_scale, kLargestScale)) {
        throw FileError(source, "link '" + link + "': " + what + " mesh scale beyond " +
                                    number(kLargestScale) + " on an axis");
      }
      // Callers that need only kinematics never look at meshes: the URI is kept as written, so
      // a URDF whose meshes or packages are elsewhere (or nowhere) still loads.
      if (!options.require_meshes) {
        shape.mesh_file = mesh.filename;
        if (options.resolve_meshes) {
          try {
            shape.mesh_file = resolver.resolve(mesh.filename, link);
          } catch (const FileError&) {
            // Left as written: nothing needs the file, and whoever draws it says it is missing.
          }
        }
        break;
      }
      shape.mesh_file = resolver.resolve(mesh.filename, link);
      std::error_code ec;
      if (!fs::is_regular_file(shape.mesh_file, ec)) {
        throw FileError(source, "link '" + link + "': " + what + " mesh file not found: " +
                                    shape.mesh_file.string() + " (from '" + mesh.filename + "')");
      }
      break;
    }
  }
  return shape;
}

// A URDF nests a handful of elements deep; TinyXML parses (and frees) nested elements
// recursively, so a file of 100,000 nested tags overflows the stack: a crash, not an error.
constexpr int kMaxXmlDepth = 100;

/// Refuses XML nested deeper than kMaxXmlDepth, scanning tags as TinyXML would (comments, CDATA,
/// declarations and quoted attribute values skipped); malformed XML is left to TinyXML.
void check_xml_depth(const std::string& xml, const std::string& source) {
  int depth = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? xml.size() : at + std::char_traits<char>::length(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i + 9, "]]>");
    } else if (i + 1 < xml.size() && (xml[i + 1] == '?' || xml[i + 1] == '!')) {
      i = skip_past(i + 2, ">");
    } else if (i + 1 < xml.size() && xml[i + 1] == '/') {
      --depth;
      i = skip_past(i + 2, ">");
    } else {
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (j >= xml.size()) return;
      if (xml[j - 1] != '/' && ++depth > kMaxXmlDepth) {
        throw FileError(source, "XML elements nested more than " + std::to_string(kMaxXmlDepth) +
                                    " deep: not a URDF");
      }
      i = j + 1;
    }
  }
}

/// Names end up in JSON output (arm info, joint maps), which must be valid UTF-8.
void check_name(const char* name, const char* what, const std::string& source) {
  if (const auto offset = invalid_utf8_offset(name)) {
    throw FileError(source, std::string(what) + " name '" + printable(name) +
                                "' is not valid UTF-8 (byte " + std::to_string(*offset) + ")");
  }
}

/// urdfdom 3.0 passes some messages holding attribute values to printf as the format (fuzzing:
/// `<box size="0.03 0.095%0n104"/>` made it write through a null pointer): no attribute value
/// may hold a '%'.
void check_no_percent_sign(const TiXmlElement& root, const std::string& source) {
  std::vector<const TiXmlElement*> pending{&root};  // the depth is bounded by check_xml_depth
  while (!pending.empty()) {
    const TiXmlElement* element = pending.back();
    pending.pop_back();
    for (const TiXmlAttribute* a = element->FirstAttribute(); a != nullptr; a = a->Next())
      if (std::strchr(a->Value(), '%') != nullptr)
        throw FileError(source, "<" + std::string(element->Value()) + "> (line " +
                                    std::to_string(element->Row()) + "): attribute '" + a->Name() +
                                    "' holds a '%', which the URDF parser would read as a "
                                    "printf format (no URDF value needs one)");
    for (const TiXmlElement* child = element->FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement())
      pending.push_back(child);
  }
}

/// Checks the XML and the link tree before urdfdom sees them: clearer messages (line numbers,
/// the names involved), and urdfdom 3.0 leaks its half-built model on a tree with a loop.
void check_xml_tree(const std::string& xml, const std::string& source) {
  // TinyXML (urdfdom's parser) skips a UTF-8 sequence by the length its first byte announces,
  // past the text's end when the file ends inside one (a heap overflow, from fuzzing): the
  // text must be UTF-8, as XML without an encoding declaration is.
  if (const auto offset = invalid_utf8_offset(xml))
    throw FileError(source, "not UTF-8 text: byte " + std::to_string(*offset) +
                                " starts no valid UTF-8 character (a URDF is UTF-8 XML)");
  check_xml_depth(xml, source);
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    throw FileError(source, "malformed XML at line " + std::to_string(document.ErrorRow()) +
                                ", column " + std::to_string(document.ErrorCol()) + ": " +
                                document.ErrorDesc());
  }
  const TiXmlElement* robot = document.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    throw FileError(source, "not a URDF: the root element is not <robot>");
  }
  check_no_percent_sign(*robot, source);
  if (const char* name = robot->Attribute("name")) check_name(name, "robot", source);
  std::set<std::string> links;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr) throw FileError(source, "a <link> without a name");
    check_name(name, "link", source);
    if (!links.insert(name).second)
      throw FileError(source, "link '" + std::string(name) + "' defined twice");
  }
  if (links.empty()) throw FileError(source, "the URDF has no links");
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name_attribute = joint->Attribute("name");
    const std::string name = name_attribute != nullptr ? name_attribute : "";
    check_name(name.c_str(), "joint", source);
    const auto link_of = [&](const char* tag) {
      const TiXmlElement* element = joint->FirstChildElement(tag);
      const char* link = element != nullptr ? element->Attribute("link") : nullptr;
      if (link == nullptr)
        throw FileError(source, "joint '" + name + "' has no <" + tag + " link=...>");
      if (links.count(link) == 0) {
        throw FileError(source,
                        "joint '" + name + "' names unknown " + tag + " link '" + link + "'");
      }
      return std::string(link);
    };
    const std::string parent = link_of("parent");
    const std::string child = link_of("child");
    const auto [it, inserted] = parent_of.emplace(child, parent);
    if (!inserted) {
      throw FileError(source, "link '" + child + "' has two parents ('" + it->second + "' and '" +
                                  parent + "', joint '" + name + "'): not a tree");
    }
  }
  for (const std::string& start : links) {
    std::string link = start;
    for (std::size_t steps = 0; parent_of.count(link) != 0; ++steps) {
      if (steps > links.size()) {
        throw FileError(source, "the joints form a loop through link '" + start + "': not a tree");
      }
      link = parent_of.at(link);
    }
  }
  if (links.size() - parent_of.size() != 1) {
    throw FileError(source, "the URDF has " + std::to_string(links.size() - parent_of.size()) +
                                " root links (links without a parent joint), a tree has one");
  }
}

JointType convert_type(const urdf::Joint& joint, const std::string& source) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
      return JointType::Revolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::Continuous;
    case urdf::Joint::PRISMATIC:
      return JointType::Prismatic;
    case urdf::Joint::FIXED:
      return JointType::Fixed;
    default:
      throw FileError(source, "joint '" + joint.name +
                                  "': only revolute, continuous, prismatic and fixed joints are "
                                  "supported (floating and planar are not)");
  }
}

}  // namespace

KinematicModel KinematicModel::load(const std::filesystem::path& urdf_file,
                                    const UrdfOptions& options) {
  std::error_code ec;
  if (!fs::exists(urdf_file, ec)) throw FileError(urdf_file.string(), "file not found");
  if (!fs::is_regular_file(urdf_file, ec)) throw FileError(urdf_file.string(), "not a file");
  std::ifstream in(urdf_file, std::ios::binary);
  if (!in) throw FileError(urdf_file.string(), "cannot open for reading");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(urdf_file.string(), "read error");
  const fs::path base_dir = fs::absolute(urdf_file, ec).parent_path();
  return from_urdf_string(text.str(), urdf_file.string(), base_dir, options);
}

KinematicModel KinematicModel::from_urdf_string(const std::string& xml,
                                                const std::string& source_name,
                                                const std::filesystem::path& base_dir,
                                                const UrdfOptions& options) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw FileError(source_name, "empty URDF");
  }
  check_xml_tree(xml, source_name);
  urdf::ModelInterfaceSharedPtr parsed;
  std::string urdfdom_errors;
  {
    UrdfdomMessageCapture capture;
    parsed = urdf::parseURDF(xml);
    urdfdom_errors = capture.errors();
  }
  // urdfdom drops a <collision> or <visual> it cannot parse (radius="nan", a bad mesh scale),
  // logs an error and still returns the model: a link without its geometry, which the collision
  // check would then never hit. Any error it logs refuses the file.
  if (!parsed || !urdfdom_errors.empty()) {
    throw FileError(source_name, "invalid URDF: " + (urdfdom_errors.empty()
                                                         ? std::string("urdfdom gave no reason")
                                                         : printable(urdfdom_errors)));
  }
  if (!parsed->getRoot()) throw FileError(source_name, "invalid URDF: no root link");

  KinematicModel model;
  model.name_ = parsed->getName();
  model.source_ = source_name;
  MeshResolver resolver(source_name, base_dir);

  // Depth-first from the root: parents get smaller indices than children, and every link is
  // reached exactly once (urdfdom has already refused loops and links with two parents). Links
  // unreachable from the root cannot exist in a tree urdfdom accepted, but are checked below.
  std::vector<urdf::LinkConstSharedPtr> stack{parsed->getRoot()};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    const std::size_t link_index = model.links_.size();
    Link out;
    out.name = link->name;
    if (link->parent_joint) {
      const auto joint_index = model.find_joint(link->parent_joint->name);
      if (!joint_index) throw FileError(source_name, "internal: joint order");
      out.parent_joint = *joint_index;
      model.joints_[*joint_index].child_link = link_index;
    }
    for (const auto& collision : link->collision_array) {
      if (collision) {
        out.collision.push_back(
            convert_shape(*collision, "collision", link->name, resolver, source_name, options));
      }
    }
    for (const auto& visual : link->visual_array) {
      if (visual && visual->geometry) {
        out.visual.push_back(
            convert_shape(*visual, "visual", link->name, resolver, source_name, options));
      }
    }
    model.links_.push_back(std::move(out));
    std::vector<urdf::LinkConstSharedPtr> children;
    for (const auto& child_joint : link->child_joints) {
      const urdf::Joint& uj = *child_joint;
      Joint joint;
      joint.name = uj.name;
      joint.type = convert_type(uj, source_name);
      joint.parent_link = link_index;
      joint.origin = to_isometry(uj.parent_to_joint_origin_transform);
      if (!within(joint.origin.translation(), kLargestLength)) {
        throw FileError(source_name, "joint '" + uj.name + "': origin more than " +
                                         number(kLargestLength) +
                                         " m from its parent (wrong units?)");
      }
      if (joint.movable()) {
        const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
        if (!finite(axis) || axis.norm() < 1e-12) {
          throw FileError(source_name, "joint '" + uj.name + "': zero or invalid axis");
        }
        joint.axis = axis.normalized();
      }
      if (joint.type == JointType::Continuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else if (joint.movable()) {
        if (!uj.limits) throw FileError(source_name, "joint '" + uj.name + "': no <limit>");
        joint.lower = uj.limits->lower;
        joint.upper = uj.limits->upper;
        if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper) ||
            joint.lower > joint.upper) {
          throw FileError(source_name, "joint '" + uj.name + "': invalid limits (lower > upper)");
        }
        const bool prismatic = joint.type == JointType::Prismatic;
        const double largest = prismatic ? kLargestLength : kLargestAngle;
        if (std::max(std::abs(joint.lower), std::abs(joint.upper)) > largest) {
          throw FileError(source_name,
                          "joint '" + uj.name + "': limit " +
                              number(std::abs(joint.lower) > largest ? joint.lower : joint.upper) +
                              (prismatic ? " m is beyond " : " rad is beyond ") + number(largest) +
                              (prismatic ? " m (wrong units?)"
                                         : " rad (an unlimited joint is type \"continuous\")"));
        }
      }
      model.joints_.push_back(std::move(joint));
      model.topological_joints_.push_back(model.joints_.size() - 1);
      children.push_back(parsed->getLink(uj.child_link_name));
      if (!children.back()) {
        throw FileError(source_name, "joint '" + uj.name + "' names unknown child link '" +
                                         uj.child_link_name + "'");
      }
    }
    // Reversed onto the stack, so children are visited in urdfdom's order.
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  if (model.links_.size() != parsed->links_.size()) {
    throw FileError(source_name, "invalid URDF: some links are not connected to the root '" +
                                     parsed->getRoot()->name + "'");
  }
  // Mimic references resolve only after every joint has an index.
  for (const auto& [name, uj] : parsed->joints_) {
    if (!uj->mimic) continue;
    const std::size_t index = *model.find_joint(name);
    const auto master = model.find_joint(uj->mimic->joint_name);
    if (!master) {
      throw FileError(source_name,
                      "joint '" + name + "' mimics unknown joint '" + uj->mimic->joint_name + "'");
    }
    if (!model.joints_[*master].movable() || model.joints_[*master].mimic || *master == index) {
      throw FileError(source_name, "joint '" + name + "' mimics '" + uj->mimic->joint_name +
                                       "', which is fixed, itself or a mimic joint");
    }
    if (!std::isfinite(uj->mimic->multiplier) || !std::isfinite(uj->mimic->offset) ||
        std::abs(uj->mimic->multiplier) > kLargestMultiplier ||
        std::abs(uj->mimic->offset) > kLargestAngle) {
      throw FileError(source_name, "joint '" + name +
                                       "': mimic multiplier or offset is not finite "
                                       "or beyond " +
                                       number(kLargestMultiplier) + " / " + number(kLargestAngle));
    }
    model.joints_[index].mimic = JointMimic{*master, uj->mimic->multiplier, uj->mimic->offset};
  }
  model.warnings_ = std::move(resolver.warnings());
  return model;
}

}  // namespace graspmap
