// RobotModel loading: URDF via urdfdom, config via parse_robot_config, cross-validated. Every error
// names the file, the line where known, the element, what is wrong and the fix.
#include "control/model/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "control/model/mesh_shape.hpp"
#include "control/model/urdf_scan.hpp"

namespace capstep::control {

namespace {

/// urdfdom reports what it could not parse only through console_bridge: this collects the
/// messages of one parse so the loader can put them, and the line of the element they name, into
/// its error. Load time only; the handler is swapped under a lock.
class UrdfdomMessages : public console_bridge::OutputHandler {
 public:
  UrdfdomMessages() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~UrdfdomMessages() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomMessages(const UrdfdomMessages&) = delete;
  UrdfdomMessages& operator=(const UrdfdomMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  const std::vector<std::string>& messages() const noexcept { return messages_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::vector<std::string> messages_;
};

/// The line of the first joint or link a urdfdom message names in brackets ("... for joint
/// [left_knee]: ..."), 0 if none.
int line_named_in(const std::vector<std::string>& messages, const detail::UrdfScan& scan) {
  for (const std::string& m : messages) {
    for (std::size_t open = m.find('['); open != std::string::npos; open = m.find('[', open + 1)) {
      const std::size_t close = m.find(']', open);
      if (close == std::string::npos) break;
      const std::string name = m.substr(open + 1, close - open - 1);
      if (const int j = scan.line_of_joint(name); j > 0) return j;
      if (const int l = scan.line_of_link(name); l > 0) return l;
    }
  }
  return 0;
}


std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open " + what + "; check the path (run from the " +
                             "repository root or pass an absolute path)");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Matrix3d to_matrix(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}

Eigen::Vector3d to_vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

// Plausibility bounds for a humanoid, so nothing absurd (1e308, inf) reaches the physics or the
// controller: ODE asserts on non-normalisable quaternions long before it reports anything useful.
constexpr double kMaxLinkMassKg = 200.0;
constexpr double kMaxInertiaKgM2 = 100.0;
constexpr double kMaxOffsetM = 5.0;  // any origin or collision offset within a link
constexpr double kMaxShapeSizeM = 5.0;
constexpr double kMaxJointLimitRad = 100.0;


Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

/// Builds a RobotModel; the only writer of its private state.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const std::string& urdf_xml, const std::string& yaml, const std::string& urdf_name,
                    const std::string& cfg_name)
      : xml_(urdf_xml), file_(urdf_name), cfg_file_(cfg_name) {
    m_.config_ = parse_robot_config(yaml, cfg_name);
  }

  RobotModel build() {
    scan_ = detail::scan_urdf(xml_);
    detail::check_urdf_tree(scan_, file_);
    check_joint_types();
    urdf::ModelInterfaceSharedPtr urdf;
    std::vector<std::string> urdfdom_messages;
    {
      UrdfdomMessages capture;
      urdf = urdf::parseURDF(xml_);
      urdfdom_messages = capture.messages();
    }
    if (!urdf) {
      // urdfdom says what only on its console (captured above): the line is tinyxml2's for an
      // XML error, else that of the link or joint its message names, else the <robot> element's.
      tinyxml2::XMLDocument doc;
      if (doc.Parse(xml_.c_str(), xml_.size()) != tinyxml2::XML_SUCCESS) {
        fail(doc.ErrorLineNum(), std::string("the XML is malformed: ") + doc.ErrorStr(),
             "fix the XML syntax of the element starting at this line (an unclosed or "
             "mismatched end tag)");
      }
      std::string said;
      for (const std::string& m : urdfdom_messages) said += (said.empty() ? "" : "; ") + m;
      int line = line_named_in(urdfdom_messages, scan_);
      if (line <= 0) {
        const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
        line = robot != nullptr ? robot->GetLineNum() : 1;
      }
      fail(line,
           "urdfdom could not parse the robot description" +
               (said.empty() ? std::string() : ": " + said),
           "fix the element at this line");
    }
    m_.name_ = urdf->getName();
    order_joints(*urdf);
    add_link(*urdf, urdf->getRoot(), -1, -1);
    add_subtree(*urdf, urdf->getRoot(), 0);
    resolve_frames();
    m_.total_mass_ = 0.0;
    for (std::size_t i = 0; i < m_.link_count_; ++i) {
      const Link& l = m_.links_[i];
      m_.total_mass_ += l.mass;
    }
    return std::move(m_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what, const std::string& fix) const {
    throw std::runtime_error(file_ + ":" + std::to_string(line) + ": " + what + "; " + fix);
  }
  [[noreturn]] void fail_cfg(int line, const std::string& what, const std::string& fix) const {
    throw std::runtime_error(cfg_file_ + ":" + std::to_string(line) + ": " + what + "; " + fix);
  }

  void check_joint_types() const {
    for (const auto& j : scan_.joints) {
      if (j.type != "revolute" && j.type != "continuous" && j.type != "fixed") {
        fail(j.line, "joint '" + j.name + "' has unsupported type '" + j.type + "'",
             "capstep models revolute, continuous and fixed joints only (a floating base is "
             "implicit)");
      }
    }
  }

  // Actuated joints take the config's order; every URDF revolute joint needs a config entry and
  // vice versa.
  void check_offset(int line, const std::string& what, const urdf::Vector3& p) const {
    for (const double v : {p.x, p.y, p.z}) {
      if (!(std::abs(v) <= kMaxOffsetM)) {
        std::ostringstream m;
        m << what << " has an offset of " << v << " m (offsets are within +-" << kMaxOffsetM
          << " m)";
        fail(line, m.str(), "give xyz in metres");
      }
    }
  }

  void order_joints(const urdf::ModelInterface& urdf) {
    const auto& cfg = m_.config_.joints;
    if (cfg.size() > kMaxDof) {
      fail_cfg(cfg[kMaxDof].line, "more than " + std::to_string(kMaxDof) + " actuated joints",
               "capstep supports at most kMaxJoints actuated joints");
    }
    for (const auto& jc : cfg) {
      const auto j = urdf.getJoint(jc.name);
      if (!j) {
        fail_cfg(jc.line, "joint '" + jc.name + "' is not in " + file_,
                 "fix the name or add the joint to the URDF");
      }
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS) {
        fail_cfg(jc.line, "joint '" + jc.name + "' is a fixed joint in " + file_,
                 "list only revolute and continuous joints under `joints`");
      }
      if (j->type == urdf::Joint::CONTINUOUS && !jc.has_limits) {
        fail_cfg(jc.line, "joint '" + jc.name + "' is continuous in " + file_ + ":" +
                              std::to_string(scan_.line_of_joint(jc.name)) + " and has no limits",
                 "add `limits_deg: [lower, upper]` to its entry (the range the robot may use)");
      }
      config_index_[jc.name] = static_cast<int>(config_index_.size());
    }
    for (const auto& j : scan_.joints) {
      if ((j.type == "revolute" || j.type == "continuous") && !config_index_.count(j.name)) {
        fail(j.line, j.type + " joint '" + j.name + "' has no servo in " + cfg_file_,
             "add `- {name: " + j.name + ", model: ..., servos: [...]}` under `joints`");
      }
    }
    m_.dof_ = cfg.size();
    m_.joint_count_ = m_.dof_;
  }

  void add_link(const urdf::ModelInterface& urdf, const urdf::LinkConstSharedPtr& ul, int parent,
                int parent_joint) {
    if (m_.link_count_ >= kMaxLinks) {
      fail(scan_.line_of_link(ul->name), "more than " + std::to_string(kMaxLinks) + " links",
           "merge fixed links or raise kMaxLinks");
    }
    (void)urdf;
    Link& l = m_.links_[m_.link_count_];
    l.name = ul->name;
    l.parent = parent;
    l.parent_joint = parent_joint;
    const int line = scan_.line_of_link(ul->name);
    const bool on_fixed = parent_joint >= 0 && m_.joints_[static_cast<std::size_t>(parent_joint)].type ==
                                                    JointType::fixed;
    if (!ul->inertial) {
      if (!on_fixed || !ul->child_links.empty()) {
        fail(line, "link '" + ul->name + "' has no <inertial>",
             "add <inertial> with <mass> and <inertia> (only leaf links on fixed joints may be "
             "massless frames)");
      }
      l.is_frame = true;
    } else {
      const auto& in = *ul->inertial;
      if (!(in.mass > 0.0) || !(in.mass <= kMaxLinkMassKg)) {
        std::ostringstream s;
        s << "link '" << ul->name << "' has mass " << in.mass << " kg (a humanoid's links are in (0, "
          << kMaxLinkMassKg << "] kg)";
        fail(line, s.str(), "give every link a positive mass in kg (or remove <inertial> from a "
                            "massless frame on a fixed joint)");
      }
      for (const double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz}) {
        if (!(std::abs(v) <= kMaxInertiaKgM2)) {
          std::ostringstream s;
          s << "link '" << ul->name << "' has an inertia entry " << v
            << " kg m^2 (bound: |I| <= " << kMaxInertiaKgM2 << ")";
          fail(line, s.str(), "give <inertia> finite values in kg m^2");
        }
      }
      check_offset(line, "link '" + ul->name + "' <inertial><origin>", in.origin.position);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
      const auto ev = eig.eigenvalues();
      if (ev.minCoeff() < -1e-12 || ev[0] + ev[1] < ev[2] * (1.0 - 1e-9) - 1e-12) {
        fail(line, "link '" + ul->name + "' has an inertia that is not physical",
             "use a positive definite inertia satisfying the triangle inequality");
      }
      const Eigen::Matrix3d R = to_matrix(in.origin.rotation);
      l.mass = in.mass;
      l.com_in_link = to_vec(in.origin.position);
      l.inertia_about_com_in_link = R * I * R.transpose();
    }
    for (const auto& c : ul->collision_array) {
      if (!c || !c->geometry) continue;
      if (l.shape_count >= kMaxShapesPerLink) {
        fail(line, "link '" + ul->name + "' has more than " + std::to_string(kMaxShapesPerLink) +
                       " collision elements",
             "merge collision shapes");
      }
      check_offset(line, "link '" + ul->name + "' <collision><origin>", c->origin.position);
      CollisionShape& s = l.shapes[l.shape_count++];
      s.X_link_shape.R = to_matrix(c->origin.rotation);
      s.X_link_shape.p = to_vec(c->origin.position);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          s.type = ShapeType::box;
          s.size = to_vec(static_cast<const urdf::Box&>(*c->geometry).dim);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.type = ShapeType::cylinder;
          s.size = {g.radius, g.length, 0.0};
          break;
        }
        case urdf::Geometry::SPHERE: {
          s.type = ShapeType::sphere;
          s.size = {static_cast<const urdf::Sphere&>(*c->geometry).radius, 0.0, 0.0};
          break;
        }
        case urdf::Geometry::MESH: {
          mesh_box(static_cast<const urdf::Mesh&>(*c->geometry), ul->name, line, s);
          break;
        }
        default:
          fail(line, "link '" + ul->name + "' has an unknown collision geometry",
               "use box, cylinder, sphere or mesh collision shapes");
      }
      const int dims = s.type == ShapeType::box ? 3 : s.type == ShapeType::cylinder ? 2 : 1;
      for (int k = 0; k < dims; ++k) {
        if (!(s.size[k] > 0.0) || !(s.size[k] <= kMaxShapeSizeM)) {
          std::ostringstream m;
          m << "link '" << ul->name << "' has a collision size of " << s.size[k]
            << " m (sizes are in (0, " << kMaxShapeSizeM << "] m)";
          fail(line, m.str(), "give the box, cylinder or sphere positive sizes in metres");
        }
      }
    }
    ++m_.link_count_;
  }

  // A mesh becomes its vertices' bounding box (mesh_shape.hpp says why), placed in the link.
  void mesh_box(const urdf::Mesh& mesh, const std::string& link, int line, CollisionShape& s) const {
    std::vector<std::string> dirs;
    const std::filesystem::path cfg_dir = std::filesystem::path(cfg_file_).parent_path();
    for (const auto& d : m_.config_.mesh_search_path) {
      dirs.push_back(std::filesystem::path(d).is_absolute() ? d : (cfg_dir / d).string());
    }
    std::vector<std::string> tried;
    const std::string path = detail::resolve_mesh_path(mesh.filename, file_, dirs, tried);
    if (path.empty()) {
      std::string looked;
      for (const auto& t : tried) looked += (looked.empty() ? "" : ", ") + t;
      fail(line, "link '" + link + "' collision mesh '" + mesh.filename + "' not found (looked at: " +
                     (looked.empty() ? "nothing: no search folder" : looked) + ")",
           "fix the path (relative paths are relative to the URDF), or for package:// add the "
           "folder holding the package to mesh_search_path in " + cfg_file_ +
           " or to ROS_PACKAGE_PATH");
    }
    detail::MeshBounds b;
    try {
      b = detail::mesh_bounds(path, to_vec(mesh.scale));
    } catch (const std::exception& e) {
      fail(line, "link '" + link + "' collision mesh '" + path + "': " + e.what(),
           "give an STL or DAE file assimp reads");
    }
    const Eigen::Vector3d centre = 0.5 * (b.min + b.max);
    s.type = ShapeType::box;
    s.size = b.max - b.min;
    s.X_link_shape.p += s.X_link_shape.R * centre;
  }

  void add_subtree(const urdf::ModelInterface& urdf, const urdf::LinkConstSharedPtr& ul, int index) {
    // Children in joint order: actuated joints in config order, then fixed joints by name.
    std::vector<urdf::JointSharedPtr> kids(ul->child_joints.begin(), ul->child_joints.end());
    auto rank = [&](const urdf::JointSharedPtr& j) {
      const auto it = config_index_.find(j->name);
      return it == config_index_.end() ? static_cast<int>(kMaxDof) : it->second;
    };
    std::sort(kids.begin(), kids.end(), [&](const auto& a, const auto& b) {
      return rank(a) != rank(b) ? rank(a) < rank(b) : a->name < b->name;
    });
    for (const auto& uj : kids) {
      const int joint_index = add_joint(*uj, index);
      const int child = static_cast<int>(m_.link_count_);
      add_link(urdf, urdf.getLink(uj->child_link_name), index, joint_index);
      Joint& j = m_.joints_[static_cast<std::size_t>(joint_index)];
      j.child_link = child;
      add_subtree(urdf, urdf.getLink(uj->child_link_name), child);
    }
  }

  int add_joint(const urdf::Joint& uj, int parent_link) {
    const int line = scan_.line_of_joint(uj.name);
    int index = 0;
    const bool actuated = uj.type == urdf::Joint::REVOLUTE || uj.type == urdf::Joint::CONTINUOUS;
    if (actuated) {
      index = config_index_.at(uj.name);
    } else {
      if (m_.joint_count_ >= kMaxModelJoints) {
        fail(line, "more than " + std::to_string(kMaxModelJoints) + " joints", "merge fixed links");
      }
      index = static_cast<int>(m_.joint_count_++);
    }
    Joint& j = m_.joints_[static_cast<std::size_t>(index)];
    j.name = uj.name;
    j.parent_link = parent_link;
    check_offset(line, "joint '" + uj.name + "' <origin>", uj.parent_to_joint_origin_transform.position);
    j.X_parent_child_zero.R = to_matrix(uj.parent_to_joint_origin_transform.rotation);
    j.X_parent_child_zero.p = to_vec(uj.parent_to_joint_origin_transform.position);
    if (uj.type == urdf::Joint::FIXED) {
      j.type = JointType::fixed;
      return index;
    }
    j.type = JointType::revolute;
    j.q_index = index;
    const Eigen::Vector3d axis = to_vec(uj.axis);
    if (!(axis.norm() > 1e-9)) {
      fail(line, "joint '" + uj.name + "' has a zero axis", "give <axis xyz=\"...\"> a unit vector");
    }
    j.axis_in_child = axis.normalized();
    const JointConfig& jc = m_.config_.joints[static_cast<std::size_t>(index)];
    const ServoRating r = servo_rating(jc.model, m_.config_.supply_voltage_v);
    const bool continuous = uj.type == urdf::Joint::CONTINUOUS;
    if (!uj.limits && !continuous) {
      fail(line, "revolute joint '" + uj.name + "' has no <limit>",
           "add <limit lower upper effort velocity>");
    }
    if (continuous) {
      // No position limits in the URDF: the config's. Effort and velocity from the URDF if given,
      // else the servos'.
      j.lower_rad = jc.lower_rad;
      j.upper_rad = jc.upper_rad;
      j.effort_nm = uj.limits && uj.limits->effort > 0.0
                        ? uj.limits->effort
                        : r.stall_torque_nm * static_cast<double>(jc.servos.size());
      j.velocity_rad_s =
          uj.limits && uj.limits->velocity > 0.0 ? uj.limits->velocity : r.no_load_speed_rad_s;
    } else {
      j.lower_rad = uj.limits->lower;
      j.upper_rad = uj.limits->upper;
      j.effort_nm = uj.limits->effort;
      j.velocity_rad_s = uj.limits->velocity;
    }
    if (!(std::abs(j.lower_rad) <= kMaxJointLimitRad) || !(std::abs(j.upper_rad) <= kMaxJointLimitRad) ||
        !(j.effort_nm >= 0.0 && std::isfinite(j.effort_nm)) ||
        !(j.velocity_rad_s >= 0.0 && std::isfinite(j.velocity_rad_s))) {
      fail(line, "joint '" + uj.name + "' has a <limit> that is not finite",
           "give lower and upper in rad (|q| <= 100), effort and velocity >= 0");
    }
    if (!(j.lower_rad < j.upper_rad)) {
      fail(line, "joint '" + uj.name + "' has lower limit >= upper limit", "fix <limit lower upper>");
    }
    if (jc.has_limits && !continuous) {
      if (jc.lower_rad < j.lower_rad - 1e-12 || jc.upper_rad > j.upper_rad + 1e-12) {
        std::ostringstream w;
        w << "joints: '" << uj.name << "' limits_deg lie outside its URDF <limit> ("
          << file_ << ":" << line << ")";
        fail_cfg(jc.limits_line, w.str(), "narrow limits_deg to the URDF limits, or remove it");
      }
      j.lower_rad = jc.lower_rad;
      j.upper_rad = jc.upper_rad;
    }
    ServoSpec& s = j.servo;
    s.model = jc.model;
    s.count = static_cast<std::uint32_t>(jc.servos.size());
    for (std::size_t k = 0; k < jc.servos.size(); ++k) {
      s.ids[k] = static_cast<std::uint8_t>(jc.servos[k].id);
      s.direction[k] = static_cast<std::int8_t>(jc.servos[k].direction);
      s.zero_offset_rad[k] = jc.servos[k].zero_offset_rad;
    }
    s.stall_torque_nm = r.stall_torque_nm;
    s.no_load_speed_rad_s = r.no_load_speed_rad_s;
    const double max_effort = r.stall_torque_nm * s.count;
    if (j.effort_nm > max_effort * (1.0 + 1e-6) || !(j.effort_nm > 0.0)) {
      std::ostringstream w, f;
      w << "joint '" << uj.name << "' effort limit " << j.effort_nm << " N m does not fit its servos ("
        << s.count << " x " << servo_model_name(jc.model) << " = " << max_effort << " N m at "
        << m_.config_.supply_voltage_v << " V, " << cfg_file_ << ":" << jc.line << ")";
      f << "set effort in (0, " << max_effort << "] or add a servo in parallel";
      fail(line, w.str(), f.str());
    }
    if (j.velocity_rad_s > r.no_load_speed_rad_s * (1.0 + 1e-6) || !(j.velocity_rad_s > 0.0)) {
      std::ostringstream w, f;
      w << "joint '" << uj.name << "' velocity limit " << j.velocity_rad_s
        << " rad/s exceeds the no-load speed of " << servo_model_name(jc.model) << " ("
        << r.no_load_speed_rad_s << " rad/s at " << m_.config_.supply_voltage_v << " V)";
      f << "set velocity in (0, " << r.no_load_speed_rad_s << "]";
      fail(line, w.str(), f.str());
    }
    return index;
  }

  void resolve_frames() {
    const RobotConfig& cfg = m_.config_;
    for (Foot f : {Foot::left, Foot::right}) {
      const std::string& name = f == Foot::left ? cfg.soles.left : cfg.soles.right;
      const int sole = m_.find_link(name);
      if (sole < 0) {
        fail_cfg(f == Foot::left ? cfg.soles.line_left : cfg.soles.line_right,
                 std::string("soles.") + (f == Foot::left ? "left" : "right") + ": link '" + name +
                     "' is not in " + file_,
                 "name the URDF link of the sole frame (under the ankle, z normal to the sole), "
                 "or add a massless <link> on a fixed joint there");
      }
      m_.sole_link_[static_cast<std::size_t>(f)] = sole;
      // The foot: the sole frame's first ancestor (or itself) with collision geometry, up to the
      // first link that moves (the ankle roll joint's child).
      bool collides = false;
      for (int l = sole; l > 0; l = m_.links_[static_cast<std::size_t>(l)].parent) {
        const Link& lk = m_.links_[static_cast<std::size_t>(l)];
        if (lk.shape_count > 0) collides = true;
        if (collides || m_.joints_[static_cast<std::size_t>(lk.parent_joint)].type != JointType::fixed) {
          if (!collides) {
            fail(scan_.line_of_link(lk.name),
                 "foot link '" + lk.name + "' (of sole '" + name + "') has no <collision>",
                 "give the foot a <collision> (box or mesh) whose bottom is the sole: without it the "
                 "robot falls through the floor");
          }
          break;
        }
      }
      // The leg's revolute joints, root to foot.
      std::vector<int> chain;
      for (int l = sole; l > 0; l = m_.links_[static_cast<std::size_t>(l)].parent) {
        const Joint& j = m_.joints_[static_cast<std::size_t>(m_.links_[static_cast<std::size_t>(l)].parent_joint)];
        if (j.type == JointType::revolute) chain.push_back(j.q_index);
      }
      if (chain.size() != 6) {
        fail(scan_.line_of_link(std::string(name)),
             "the chain from the trunk to '" + std::string(name) + "' has " +
                 std::to_string(chain.size()) + " revolute joints",
             "a leg needs 6: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll");
      }
      std::reverse(chain.begin(), chain.end());
      std::copy(chain.begin(), chain.end(), m_.leg_joints_[static_cast<std::size_t>(f)].begin());
    }
    auto mount = [&](const SensorConfig& s, const char* key) {
      SensorMount out;
      out.link = m_.find_link(s.link);
      if (out.link < 0) {
        fail_cfg(s.line, std::string(key) + ".link: link '" + s.link + "' is not in " + file_,
                 "name the URDF link the board is screwed to");
      }
      out.R_link_sensor = rpy_matrix(s.rpy_rad);
      return out;
    };
    m_.imu_ = mount(cfg.imu, "imu");
    m_.compass_ = mount(cfg.compass, "compass");
    for (std::size_t k = 0; k < cfg.standing_pose_rad.size(); ++k) {
      const auto& [name, rad] = cfg.standing_pose_rad[k];
      const int j = m_.find_joint(name);
      const Joint& jt = m_.joints_[static_cast<std::size_t>(j)];
      if (rad < jt.lower_rad || rad > jt.upper_rad) {
        std::ostringstream lim;
        lim << "choose an angle within the joint's limits [" << jt.lower_rad * 180.0 / std::numbers::pi << ", "
            << jt.upper_rad * 180.0 / std::numbers::pi << "] deg";
        fail_cfg(cfg.standing_pose_lines[k],
                 "standing_pose_deg." + name + " lies outside the joint limits", lim.str());
      }
      m_.standing_pose_[static_cast<std::size_t>(j)] = rad;
    }
  }

  const std::string& xml_;
  std::string file_, cfg_file_;
  detail::UrdfScan scan_;
  std::map<std::string, int> config_index_;
  RobotModel m_;
};

RobotModel RobotModel::load(const std::string& urdf_path, const std::string& config_path) {
  const std::string xml = read_file(urdf_path, "the URDF");
  const std::string yaml = read_file(config_path, "the robot config");
  return RobotModelBuilder(xml, yaml, urdf_path, config_path).build();
}

RobotModel RobotModel::from_strings(const std::string& urdf_xml, const std::string& config_yaml,
                                    const std::string& urdf_name, const std::string& config_name) {
  return RobotModelBuilder(urdf_xml, config_yaml, urdf_name, config_name).build();
}

int RobotModel::find_link(std::string_view n) const noexcept {
  for (std::size_t i = 0; i < link_count_; ++i) {
    if (links_[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::find_joint(std::string_view n) const noexcept {
  for (std::size_t i = 0; i < joint_count_; ++i) {
    if (joints_[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

std::size_t RobotModel::link_index(std::string_view n) const {
  const int i = find_link(n);
  if (i < 0) throw std::runtime_error("robot model '" + name_ + "' has no link '" + std::string(n) + "'");
  return static_cast<std::size_t>(i);
}

std::size_t RobotModel::joint_index(std::string_view n) const {
  const int i = find_joint(n);
  if (i < 0) throw std::runtime_error("robot model '" + name_ + "' has no joint '" + std::string(n) + "'");
  return static_cast<std::size_t>(i);
}

}  // namespace capstep::control
