#include "core/robot/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/common/numbers.h"
#include "core/robot/link_inertia.h"

namespace scs {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// PackageMap

void PackageMap::add(const std::string& name, const std::string& dir) { explicit_[name] = dir; }

Expected<void> PackageMap::add_spec(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
    return Diagnostic{"", 0, 0, "--package-path expects NAME=DIR, got '" + spec + "'", ""};
  }
  add(spec.substr(0, eq), spec.substr(eq + 1));
  return {};
}

void PackageMap::add_search_path_list(const std::string& list) {
  std::stringstream ss(list);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (!dir.empty()) search_dirs_.push_back(dir);
  }
}

std::string PackageMap::find(const std::string& name) const {
  if (auto it = explicit_.find(name); it != explicit_.end()) return it->second;
  std::error_code ec;
  for (const std::string& dir : search_dirs_) {
    // ROS convention: a directory on the path is either the package or holds it.
    const fs::path d(dir);
    if (d.filename() == name && fs::is_directory(d, ec)) return d.string();
    if (fs::is_directory(d / name, ec)) return (d / name).string();
  }
  return {};
}

PackageMap PackageMap::from_environment() {
  PackageMap map;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) map.add_search_path_list(env);
  return map;
}

namespace {

// ---------------------------------------------------------------------------
// console_bridge capture: urdfdom reports through it; we turn it into diagnostics.

class CapturingOutputHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

std::mutex& console_bridge_mutex() {
  static std::mutex m;
  return m;
}

// ---------------------------------------------------------------------------
// XML pre-pass with line numbers: urdfdom reports no positions and accepts
// "1.0abc" in several places, so numbers and joint types are checked here.

struct XmlIndex {
  std::unordered_map<std::string, int> link_line;
  std::unordered_map<std::string, int> joint_line;
  std::unordered_map<std::string, int> mesh_line;  // filename attribute -> line
  std::vector<std::string> joint_order;            // as written in the file
  // Per link, the line of each <visual> / <collision> in file order (urdfdom's order):
  // its <mesh> element's if it has one. Two links may name the same mesh file.
  std::unordered_map<std::string, std::vector<int>> visual_lines, collision_lines;
};

bool is_top_level(const tinyxml2::XMLElement* e, const char* name) {
  const tinyxml2::XMLElement* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
  return parent && std::string(e->Name()) == name && std::string(parent->Name()) == "robot";
}

void index_geometry_line(const tinyxml2::XMLElement* e, XmlIndex* index) {
  const tinyxml2::XMLElement* link = e->Parent() ? e->Parent()->ToElement() : nullptr;
  if (!link || !is_top_level(link, "link") || !link->Attribute("name")) return;
  int line = e->GetLineNum();
  if (const tinyxml2::XMLElement* g = e->FirstChildElement("geometry")) {
    if (const tinyxml2::XMLElement* m = g->FirstChildElement("mesh")) line = m->GetLineNum();
  }
  auto& lines = std::string(e->Name()) == "visual" ? index->visual_lines : index->collision_lines;
  lines[link->Attribute("name")].push_back(line);
}

bool parse_number_list(const char* text, std::size_t expected, std::string* bad_token) {
  std::stringstream ss(text);
  std::string token;
  std::size_t count = 0;
  while (ss >> token) {
    if (!parse_double(token)) {
      *bad_token = token;
      return false;
    }
    ++count;
  }
  if (expected != 0 && count != expected) {
    *bad_token = text;
    return false;
  }
  return true;
}

std::string element_path(const tinyxml2::XMLElement* e) {
  std::vector<std::string> parts;
  for (const tinyxml2::XMLElement* p = e; p != nullptr;
       p = p->Parent() ? p->Parent()->ToElement() : nullptr) {
    std::string part = p->Name();
    if (part == "robot") break;
    if (const char* name = p->Attribute("name"); name && (part == "link" || part == "joint")) {
      part += " '" + std::string(name) + "'";
    }
    parts.push_back(part);
  }
  std::string out;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (!out.empty()) out += " > ";
    out += *it;
  }
  return out;
}

// Attribute -> number of values expected (0 = any count >= 1).
const std::unordered_map<std::string, std::unordered_map<std::string, std::size_t>>&
numeric_attributes() {
  static const std::unordered_map<std::string, std::unordered_map<std::string, std::size_t>> table =
      {
          {"origin", {{"xyz", 3}, {"rpy", 3}}},
          {"axis", {{"xyz", 3}}},
          {"limit", {{"lower", 1}, {"upper", 1}, {"effort", 1}, {"velocity", 1}}},
          {"mass", {{"value", 1}}},
          {"inertia", {{"ixx", 1}, {"ixy", 1}, {"ixz", 1}, {"iyy", 1}, {"iyz", 1}, {"izz", 1}}},
          {"box", {{"size", 3}}},
          {"cylinder", {{"radius", 1}, {"length", 1}}},
          {"sphere", {{"radius", 1}}},
          {"mesh", {{"scale", 3}}},
          {"color", {{"rgba", 4}}},
          {"dynamics", {{"damping", 1}, {"friction", 1}}},
          {"mimic", {{"multiplier", 1}, {"offset", 1}}},
          {"safety_controller",
           {{"soft_lower_limit", 1},
            {"soft_upper_limit", 1},
            {"k_position", 1},
            {"k_velocity", 1}}},
      };
  return table;
}

std::optional<Diagnostic> check_xml(const tinyxml2::XMLElement* e, const std::string& file,
                                    XmlIndex* index) {
  const std::string name = e->Name();
  const auto& table = numeric_attributes();
  if (auto it = table.find(name); it != table.end()) {
    for (const auto& [attr, count] : it->second) {
      const char* value = e->Attribute(attr.c_str());
      if (value == nullptr) continue;
      std::string bad;
      if (!parse_number_list(value, count, &bad)) {
        std::string msg = count > 1 && bad == value
                              ? "expected " + std::to_string(count) + " numbers, got '" + bad + "'"
                              : "bad number '" + bad + "'";
        return Diagnostic{file, e->GetLineNum(), 0, msg, element_path(e) + "@" + attr};
      }
    }
  }
  if (is_top_level(e, "link")) {
    if (const char* n = e->Attribute("name")) index->link_line[n] = e->GetLineNum();
  }
  if (name == "visual" || name == "collision") index_geometry_line(e, index);
  if (is_top_level(e, "joint")) {
    const char* n = e->Attribute("name");
    if (n) {
      index->joint_line[n] = e->GetLineNum();
      index->joint_order.emplace_back(n);
    }
    const char* type = e->Attribute("type");
    static const std::set<std::string> kKnown = {"revolute", "continuous", "prismatic", "fixed"};
    static const std::set<std::string> kUnsupported = {"floating", "planar"};
    const std::string t = type ? type : "";
    if (kUnsupported.count(t)) {
      return Diagnostic{
          file, e->GetLineNum(), 0,
          "joint type '" + t + "' is not supported (use revolute, continuous, prismatic or fixed)",
          element_path(e) + "@type"};
    }
    if (!kKnown.count(t)) {
      return Diagnostic{file, e->GetLineNum(), 0,
                        type ? "unknown joint type '" + t + "'" : "joint has no type attribute",
                        element_path(e) + "@type"};
    }
  }
  if (name == "mesh") {
    if (const char* f = e->Attribute("filename")) index->mesh_line.emplace(f, e->GetLineNum());
  }
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (auto d = check_xml(c, file, index)) return d;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Conversion from urdfdom

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

// Side of a placeholder box drawn for a missing mesh (or colliding in its place).
constexpr double kPlaceholderBox_m = 0.05;

// A geometry as read, before missing mesh files are replaced.
struct ReadGeometry {
  Geometry geometry;
  int line = 0;
  bool missing = false;      // a mesh file that does not exist
  std::string missing_what;  // "PATH (from 'URI')"
};

Geometry placeholder_box(const Eigen::Isometry3d& X_LG) {
  Geometry g;
  g.type = Geometry::Type::kBox;
  g.box_size_m = Eigen::Vector3d::Constant(kPlaceholderBox_m);
  g.X_LG = X_LG;
  g.material.name = "placeholder for a missing mesh";
  g.material.rgba = Eigen::Vector4d(1.0, 0.0, 1.0, 1.0);  // magenta: nothing real is that colour
  g.material.has_color = true;
  return g;
}

struct Converter {
  const std::string& file;
  const UrdfLoadOptions& options;
  const XmlIndex& index;
  fs::path urdf_dir;
  std::vector<std::string>* warnings;

  static int line_in(const std::unordered_map<std::string, int>& lines, const std::string& name) {
    auto it = lines.find(name);
    return it == lines.end() ? 0 : it->second;
  }
  int link_line(const std::string& n) const { return line_in(index.link_line, n); }
  int joint_line(const std::string& n) const { return line_in(index.joint_line, n); }
  // Line of the k-th <visual> or <collision> of a link (its <mesh> if it has one).
  int geometry_line(const std::string& link, bool visual, std::size_t k,
                    const std::string& uri) const {
    const auto& table = visual ? index.visual_lines : index.collision_lines;
    if (auto it = table.find(link); it != table.end() && k < it->second.size())
      return it->second[k];
    return line_in(index.mesh_line, uri);
  }

  void warn(int line, const std::string& message, const std::string& element) const {
    warnings->push_back(Diagnostic{file, line, 0, message, element}.str());
  }

  // Resolves a mesh URI to a file path. An unknown package is an error in every mode: it
  // is a missing setting (every mesh of the package would be missing), named in the message.
  Expected<std::string> resolve_mesh(const std::string& uri, int line,
                                     const std::string& where) const {
    std::string path;
    const std::string kPackage = "package://";
    const std::string kFile = "file://";
    if (uri.rfind(kPackage, 0) == 0) {
      const std::string rest = uri.substr(kPackage.size());
      const auto slash = rest.find('/');
      const std::string pkg = rest.substr(0, slash);
      const std::string dir = options.packages.find(pkg);
      if (dir.empty()) {
        return Diagnostic{file, line, 0,
                          "package '" + pkg + "' not found for mesh '" + uri +
                              "' (give --package-path " + pkg + "=DIR or set ROS_PACKAGE_PATH)",
                          where};
      }
      path = slash == std::string::npos ? dir : (fs::path(dir) / rest.substr(slash + 1)).string();
    } else if (uri.rfind(kFile, 0) == 0) {
      path = uri.substr(kFile.size());
    } else if (fs::path(uri).is_absolute()) {
      path = uri;
    } else {
      path = (urdf_dir / uri).string();
    }
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::path(path), ec);
    if (!ec) path = p.string();
    return path;
  }

  Expected<ReadGeometry> geometry(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                                  int line, const std::string& where) const {
    ReadGeometry read;
    read.line = line;
    Geometry& out = read.geometry;
    out.X_LG = to_isometry(origin);
    if (!g) return Diagnostic{file, line, 0, "geometry is missing", where};
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        out.type = Geometry::Type::kBox;
        out.box_size_m = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        out.type = Geometry::Type::kCylinder;
        out.radius_m = c.radius;
        out.length_m = c.length;
        break;
      }
      case urdf::Geometry::SPHERE: {
        out.type = Geometry::Type::kSphere;
        out.radius_m = static_cast<const urdf::Sphere&>(*g).radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*g);
        out.type = Geometry::Type::kMesh;
        out.mesh_uri = m.filename;
        out.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        auto path = resolve_mesh(m.filename, line, where + " > mesh@filename");
        if (!path) return path.error();
        out.mesh_path = path.value();
        std::error_code ec;
        if (!fs::is_regular_file(out.mesh_path, ec)) {
          read.missing = true;
          read.missing_what = out.mesh_path + " (from '" + m.filename + "')";
          if (options.strict) {
            return Diagnostic{file, line, 0, "mesh file not found: " + read.missing_what,
                              where + " > mesh@filename"};
          }
        }
        break;
      }
    }
    return read;
  }

  // Both lists of a link, with missing mesh files replaced (only ever non-strict): a visual
  // by the link's collision shapes, else a placeholder box; a collision by the link's visual
  // shapes, else a placeholder box. One warning per missing file.
  void fill_in_missing(const std::string& link_name, const std::vector<ReadGeometry>& visuals,
                       const std::vector<ReadGeometry>& collisions, Link* link) const {
    for (const ReadGeometry& v : visuals)
      if (!v.missing) link->visuals.push_back(v.geometry);
    for (const ReadGeometry& c : collisions)
      if (!c.missing) link->collisions.push_back(c.geometry);
    const std::vector<Geometry> drawn = link->visuals, colliding = link->collisions;
    const std::string where = "link '" + link_name + "'";
    bool substituted = false;
    for (const ReadGeometry& v : visuals) {
      if (!v.missing) continue;
      if (!colliding.empty()) {
        for (std::size_t k = 0; !substituted && k < colliding.size(); ++k) {
          Geometry g = colliding[k];
          if (v.geometry.material.has_color) g.material = v.geometry.material;
          link->visuals.push_back(std::move(g));
        }
        substituted = true;
      } else {
        link->visuals.push_back(placeholder_box(v.geometry.X_LG));
      }
      warn(v.line,
           "visual mesh file not found: " + v.missing_what +
               (colliding.empty() ? "; the link is drawn as a magenta placeholder box"
                                  : "; the link is drawn from its collision geometry"),
           where + " > visual > mesh@filename");
    }
    substituted = false;
    for (const ReadGeometry& c : collisions) {
      if (!c.missing) continue;
      if (!drawn.empty()) {
        if (!substituted)
          link->collisions.insert(link->collisions.end(), drawn.begin(), drawn.end());
        substituted = true;
      } else {
        Geometry box = placeholder_box(c.geometry.X_LG);
        box.material = Material{};
        link->collisions.push_back(box);
      }
      warn(c.line,
           "collision mesh file not found: " + c.missing_what +
               (drawn.empty() ? "; the link collides as a 5 cm placeholder box"
                              : "; the link collides as its visual geometry"),
           where + " > collision > mesh@filename");
    }
  }

  // A link's own data: inertial as written, visuals, collisions.
  Expected<Link> link(const urdf::Link& ulink) const {
    Link link;
    link.name = ulink.name;
    const std::string where = "link '" + link.name + "'";
    if (ulink.inertial) {
      Inertial in;
      in.mass_kg = ulink.inertial->mass;
      in.X_LC = to_isometry(ulink.inertial->origin);
      const auto& u = *ulink.inertial;
      in.I_C << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
      if (in.mass_kg < 0.0) {
        return Diagnostic{file, link_line(link.name), 0,
                          "negative mass " + std::to_string(in.mass_kg) + " kg",
                          where + " > inertial > mass@value"};
      }
      link.inertial = in;
    }
    std::vector<ReadGeometry> visuals, collisions;
    for (const auto& v : ulink.visual_array) {
      if (!v) continue;
      const int line = geometry_line(link.name, true, visuals.size(), mesh_uri(v->geometry));
      auto g = geometry(v->geometry, v->origin, line, where + " > visual");
      if (!g) return g.error();
      if (v->material) {
        Material& mat = g->geometry.material;
        mat.name = v->material->name;
        const auto& c = v->material->color;
        mat.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        // urdfdom defaults the colour to black-transparent when none is given.
        mat.has_color = !(c.r == 0 && c.g == 0 && c.b == 0 && c.a == 0);
      }
      visuals.push_back(std::move(g.value()));
    }
    for (const auto& c : ulink.collision_array) {
      if (!c) continue;
      const int line = geometry_line(link.name, false, collisions.size(), mesh_uri(c->geometry));
      auto g = geometry(c->geometry, c->origin, line, where + " > collision");
      if (!g) return g.error();
      collisions.push_back(std::move(g.value()));
    }
    fill_in_missing(link.name, visuals, collisions, &link);
    return link;
  }

  static std::string mesh_uri(const urdf::GeometrySharedPtr& g) {
    return g && g->type == urdf::Geometry::MESH ? static_cast<const urdf::Mesh&>(*g).filename
                                                : std::string();
  }
};

JointType to_joint_type(int urdf_type) {
  switch (urdf_type) {
    case urdf::Joint::REVOLUTE:
      return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::kContinuous;
    case urdf::Joint::PRISMATIC:
      return JointType::kPrismatic;
    default:
      return JointType::kFixed;
  }
}

Expected<Joint> convert_joint(const urdf::Joint& uj, int parent_link, const Converter& conv) {
  Joint j;
  j.name = uj.name;
  j.type = to_joint_type(uj.type);
  j.parent_link = parent_link;
  j.X_PJ = to_isometry(uj.parent_to_joint_origin_transform);
  const std::string jwhere = "joint '" + j.name + "'";
  if (is_movable(j.type)) {
    const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (axis.norm() < 1e-9) {
      return Diagnostic{conv.file, conv.joint_line(j.name), 0, "joint axis is zero",
                        jwhere + " > axis@xyz"};
    }
    j.axis_J = axis.normalized();
  }
  if (j.type == JointType::kContinuous) {
    j.lower = -std::numeric_limits<double>::infinity();
    j.upper = std::numeric_limits<double>::infinity();
  } else if (uj.limits) {
    j.lower = uj.limits->lower;
    j.upper = uj.limits->upper;
  }
  if (uj.limits) {
    j.velocity_limit = uj.limits->velocity;
    j.effort_limit = uj.limits->effort;
  }
  if (is_movable(j.type) && j.type != JointType::kContinuous && !(j.lower <= j.upper)) {
    return Diagnostic{conv.file, conv.joint_line(j.name), 0,
                      "lower limit " + std::to_string(j.lower) + " is above upper limit " +
                          std::to_string(j.upper),
                      jwhere + " > limit"};
  }
  return j;
}

// <mimic> read into Joint::mimic, chains (a follows b follows c) resolved to the joint that
// moves on its own. What cannot be honoured is a warning and the joint moves on its own.
void resolve_mimics(const std::vector<std::pair<int, urdf::JointMimic>>& read,
                    const Converter& conv, RobotModel* model) {
  for (const auto& [ji, m] : read) {
    Joint& j = model->joints[static_cast<std::size_t>(ji)];
    const int master = model->joint_index(m.joint_name);
    const std::string problem =
        !is_movable(j.type) ? "a fixed joint cannot mimic another; <mimic> ignored"
        : master < 0        ? "mimics joint '" + m.joint_name +
                           "', which the robot does not have; the joint moves on its own"
        : master == ji ? "mimics itself; the joint moves on its own"
        : !is_movable(model->joints[static_cast<std::size_t>(master)].type)
            ? "mimics fixed joint '" + m.joint_name + "'; the joint moves on its own"
            : "";
    if (!problem.empty()) {
      conv.warn(conv.joint_line(j.name), problem, "joint '" + j.name + "' > mimic@joint");
      continue;
    }
    j.mimic = Mimic{master, m.multiplier, m.offset};
  }
  for (Joint& j : model->joints) {
    if (!j.mimic) continue;
    Mimic total = *j.mimic;
    std::size_t steps = 0;
    // q_j = m1 q_b + o1 and q_b = m2 q_c + o2 give q_j = m1 m2 q_c + (m1 o2 + o1).
    while (const auto& next = model->joints[static_cast<std::size_t>(total.master_joint)].mimic) {
      if (++steps > model->joints.size()) break;
      total = Mimic{next->master_joint, total.multiplier * next->multiplier,
                    total.multiplier * next->offset + total.offset};
    }
    if (steps > model->joints.size()) {
      conv.warn(conv.joint_line(j.name), "mimic joints form a cycle; this one moves on its own",
                "joint '" + j.name + "' > mimic@joint");
      j.mimic.reset();
      continue;
    }
    j.mimic = total;
  }
}

std::string shape_list(const std::vector<Geometry>& shapes) {
  std::vector<std::string> names;
  for (const Geometry& g : shapes) {
    const std::string n = to_string(g.type);
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Non-strict: a moving link without <inertial> gets mass and inertia from its collision
// shapes (else its visual shapes) at kLinkDensity_kg_m3, with a warning.
void derive_missing_inertials(const Converter& conv, RobotModel* model) {
  for (Link& l : model->links) {
    if (l.parent_joint < 0 || l.inertial) continue;
    const Joint& j = model->joints[static_cast<std::size_t>(l.parent_joint)];
    if (!is_movable(j.type)) continue;
    const bool from_collision = !l.collisions.empty();
    const std::vector<Geometry>& shapes = from_collision ? l.collisions : l.visuals;
    Expected<Inertial> in = inertial_from_shapes(shapes);
    if (!in.ok()) continue;  // nothing with a volume: judged with the body's mass below
    char mass[32];
    std::snprintf(mass, sizeof mass, "%.4g", in->mass_kg);
    conv.warn(conv.link_line(l.name),
              "moving link (joint '" + j.name + "') has no <inertial>; mass " + mass +
                  " kg and inertia computed from its " + (from_collision ? "collision" : "visual") +
                  " geometry (" + shape_list(shapes) + ") at " +
                  std::to_string(static_cast<int>(kLinkDensity_kg_m3)) + " kg/m^3",
              "link '" + l.name + "'");
    l.inertial = in.value();
  }
}

// Moving bodies need mass: a link on a movable joint, together with the links fixed to it,
// is one rigid body in the simulation.
std::optional<Diagnostic> check_body_masses(const Converter& conv, RobotModel* model) {
  std::vector<double> body_mass(model->links.size(), 0.0);
  for (int i = static_cast<int>(model->links.size()) - 1; i >= 0; --i) {
    const Link& l = model->links[static_cast<std::size_t>(i)];
    body_mass[static_cast<std::size_t>(i)] += l.inertial ? l.inertial->mass_kg : 0.0;
    if (l.parent_joint >= 0) {
      const Joint& j = model->joints[static_cast<std::size_t>(l.parent_joint)];
      if (!is_movable(j.type))
        body_mass[static_cast<std::size_t>(j.parent_link)] +=
            body_mass[static_cast<std::size_t>(i)];
    }
  }
  for (std::size_t i = 0; i < model->links.size(); ++i) {
    const Link& l = model->links[i];
    if (l.parent_joint < 0) continue;
    const Joint& j = model->joints[static_cast<std::size_t>(l.parent_joint)];
    if (!is_movable(j.type) || body_mass[i] > 0.0) continue;
    if (l.inertial) {
      return Diagnostic{conv.file, conv.link_line(l.name), 0,
                        "moving link (joint '" + j.name + "') has mass " +
                            std::to_string(l.inertial->mass_kg) + " kg; it must be positive",
                        "link '" + l.name + "' > inertial > mass@value"};
    }
    if (conv.options.strict) {
      return Diagnostic{conv.file, conv.link_line(l.name), 0,
                        "moving link (joint '" + j.name +
                            "') has no mass: add an <inertial> with a positive mass",
                        "link '" + l.name + "'"};
    }
    conv.warn(conv.link_line(l.name),
              "moving link (joint '" + j.name +
                  "') has no <inertial> and no geometry with a volume to compute one from; "
                  "the simulation gives it its minimum mass",
              "link '" + l.name + "'");
  }
  return std::nullopt;
}

Expected<RobotModel> convert(const urdf::ModelInterface& urdf_model, const std::string& file,
                             const UrdfLoadOptions& options, const XmlIndex& index) {
  RobotModel model;
  model.name = urdf_model.getName();
  model.source_file = file;
  Converter conv{file, options, index, fs::path(file).parent_path(), &model.warnings};

  const urdf::LinkConstSharedPtr root = urdf_model.getRoot();
  if (!root) return Diagnostic{file, 0, 0, "robot has no root link", "robot"};

  std::unordered_map<std::string, int> joint_file_order;
  for (std::size_t i = 0; i < index.joint_order.size(); ++i)
    joint_file_order[index.joint_order[i]] = static_cast<int>(i);
  std::vector<std::pair<int, urdf::JointMimic>> mimics;

  // Depth-first from the root; children in file order so q follows the file.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{root, -1}};
  while (!stack.empty()) {
    auto [ulink, parent_joint] = stack.back();
    stack.pop_back();
    const int link_idx = static_cast<int>(model.links.size());
    Expected<Link> link = conv.link(*ulink);
    if (!link) return link.error();
    link->parent_joint = parent_joint;
    if (parent_joint >= 0)
      model.joints[static_cast<std::size_t>(parent_joint)].child_link = link_idx;
    model.links.push_back(std::move(link.value()));

    std::vector<urdf::JointSharedPtr> children(ulink->child_joints.begin(),
                                               ulink->child_joints.end());
    std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
      return joint_file_order[a->name] < joint_file_order[b->name];
    });
    // Pushed in reverse so the first child in the file is visited first.
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      const urdf::Joint& uj = **it;
      Expected<Joint> j = convert_joint(uj, link_idx, conv);
      if (!j) return j.error();
      if (uj.mimic) mimics.emplace_back(static_cast<int>(model.joints.size()), *uj.mimic);
      model.joints.push_back(j.value());
      stack.emplace_back(urdf_model.getLink(uj.child_link_name),
                         static_cast<int>(model.joints.size()) - 1);
    }
  }
  // Links were appended as visited; child_link fields are set. Number q by link order
  // (parents first, file order among siblings).
  for (const Link& l : model.links) {
    if (l.parent_joint < 0) continue;
    Joint& j = model.joints[static_cast<std::size_t>(l.parent_joint)];
    if (is_movable(j.type)) j.q_index = model.dof++;
  }
  resolve_mimics(mimics, conv, &model);
  if (!options.strict) derive_missing_inertials(conv, &model);
  if (auto d = check_body_masses(conv, &model)) return *d;
  return model;
}

Diagnostic urdfdom_failure(const std::string& file, const CapturingOutputHandler& out,
                           const XmlIndex& index) {
  std::string msg = out.errors.empty() ? "urdfdom could not parse the robot" : out.errors.front();
  int line = 0;
  std::string element;
  // Point at the joint or link urdfdom names, when it does.
  for (const auto& [name, l] : index.joint_line) {
    if (msg.find("[" + name + "]") != std::string::npos ||
        msg.find("'" + name + "'") != std::string::npos) {
      line = l;
      element = "joint '" + name + "'";
    }
  }
  if (line == 0) {
    for (const auto& [name, l] : index.link_line) {
      if (msg.find("[" + name + "]") != std::string::npos ||
          msg.find("'" + name + "'") != std::string::npos) {
        line = l;
        element = "link '" + name + "'";
      }
    }
  }
  return Diagnostic{file, line, 0, msg, element};
}

}  // namespace

Expected<RobotModel> load_urdf_string(const std::string& xml, const std::string& source_name,
                                      const UrdfLoadOptions& options) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const char* detail = doc.ErrorStr();
    return Diagnostic{source_name, doc.ErrorLineNum(), 0,
                      std::string("malformed XML: ") + (detail ? detail : doc.ErrorName()), ""};
  }
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") {
    return Diagnostic{source_name, robot ? robot->GetLineNum() : 0, 0,
                      "the root element must be <robot>", robot ? robot->Name() : ""};
  }
  XmlIndex index;
  if (auto d = check_xml(robot, source_name, &index)) return *d;

  urdf::ModelInterfaceSharedPtr parsed;
  CapturingOutputHandler handler;
  {
    std::lock_guard<std::mutex> lock(console_bridge_mutex());
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.errors.insert(handler.errors.begin(), e.what());
      parsed.reset();
    }
    console_bridge::restorePreviousOutputHandler();
  }
  if (!parsed) return urdfdom_failure(source_name, handler, index);
  auto model = convert(*parsed, source_name, options, index);
  // urdfdom's warnings first, as it found them before the conversion.
  if (model)
    model->warnings.insert(model->warnings.begin(), handler.warnings.begin(),
                           handler.warnings.end());
  return model;
}

Expected<RobotModel> load_urdf_file(const std::string& path, const UrdfLoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Diagnostic{path, 0, 0, "file not found", ""};
  if (fs::is_directory(path, ec))
    return Diagnostic{path, 0, 0, "is a directory, not a URDF file", ""};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, 0, "cannot read file", ""};
  std::stringstream ss;
  ss << in.rdbuf();
  return load_urdf_string(ss.str(), path, options);
}

}  // namespace scs
