#include "control/model/config_skeleton.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "control/model/robot_config.hpp"
#include "control/model/urdf_scan.hpp"

namespace capstep::control {
namespace {

namespace fs = std::filesystem;

bool actuated(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS;
}

Eigen::Isometry3d origin(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

struct Servo {
  ServoModel model;
  int count;
};

// The smallest servo (and count) covering a joint's effort and velocity limits at 12 V.
Servo guess_servo(const urdf::Joint& j) {
  const double effort = j.limits ? j.limits->effort : 0.0;
  const double velocity = j.limits ? j.limits->velocity : 0.0;
  for (const int count : {1, 2}) {
    for (const ServoModel m :
         {ServoModel::mx28_2, ServoModel::mx64_2, ServoModel::mx106_2, ServoModel::xm540_w270}) {
      const ServoRating r = servo_rating(m, 12.0);
      if (effort <= r.stall_torque_nm * count * (1.0 + 1e-6) &&
          velocity <= r.no_load_speed_rad_s * (1.0 + 1e-6)) {
        return {m, count};
      }
    }
  }
  return {ServoModel::xm540_w270, 2};  // the loader will say what does not fit
}

// Actuated joints from the root to `link`.
int actuated_depth(const urdf::ModelInterface& u, const urdf::LinkConstSharedPtr& link) {
  int n = 0;
  for (auto l = link; l && l->parent_joint; l = u.getLink(l->parent_joint->parent_link_name)) {
    if (actuated(*l->parent_joint)) ++n;
  }
  return n;
}

Eigen::Isometry3d pose_at_zero(const urdf::ModelInterface& u,
                               const urdf::LinkConstSharedPtr& link) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (auto l = link; l && l->parent_joint; l = u.getLink(l->parent_joint->parent_link_name)) {
    T = origin(l->parent_joint->parent_to_joint_origin_transform) * T;
  }
  return T;
}

std::vector<std::string> leg_joints(const urdf::ModelInterface& u,
                                    const urdf::LinkConstSharedPtr& sole) {
  std::vector<std::string> out;
  for (auto l = sole; l && l->parent_joint; l = u.getLink(l->parent_joint->parent_link_name)) {
    if (actuated(*l->parent_joint)) out.push_back(l->parent_joint->name);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

// A folder above the URDF called `package`: the mesh search path entry is its parent.
std::string package_root(const std::string& package, const fs::path& urdf_dir,
                         const fs::path& cfg_dir) {
  std::error_code ec;
  for (fs::path d = fs::absolute(urdf_dir, ec); !d.empty(); d = d.parent_path()) {
    if (d.filename() == package) {
      return fs::relative(d.parent_path(), fs::absolute(cfg_dir, ec), ec).string();
    }
    if (d == d.parent_path()) break;
  }
  return {};
}

}  // namespace

ConfigSkeleton make_config_skeleton(const std::string& urdf_xml, const std::string& urdf_path,
                                    const std::string& config_path,
                                    const std::vector<std::string>& standing_pose_lines) {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(urdf_xml);
  if (!u) {
    throw std::runtime_error(urdf_path +
                             ": urdfdom could not parse it; fix the URDF first "
                             "(`capstep init` needs a valid robot description)");
  }
  const detail::UrdfScan scan = detail::scan_urdf(urdf_xml);
  ConfigSkeleton out;

  // Soles: massless frames on fixed joints, six actuated joints below the root, under a link with
  // collision geometry; the lowest one on each side.
  urdf::LinkConstSharedPtr sole[2];  // left, right
  double sole_z[2] = {1e9, 1e9};
  std::vector<urdf::LinkSharedPtr> all;
  u->getLinks(all);
  for (const auto& l : all) {
    if (!l->parent_joint || l->parent_joint->type != urdf::Joint::FIXED || l->inertial) continue;
    const auto parent = u->getLink(l->parent_joint->parent_link_name);
    if (!parent || parent->collision_array.empty() || actuated_depth(*u, l) != 6) continue;
    const Eigen::Isometry3d T = pose_at_zero(*u, l);
    const int side = T.translation().y() > 0.0 ? 0 : 1;
    if (T.translation().z() < sole_z[side]) {
      sole_z[side] = T.translation().z();
      sole[side] = l;
    }
  }
  if (!sole[0] || !sole[1]) {
    throw std::runtime_error(
        urdf_path +
        ": no sole frames found (a massless <link> on a fixed joint, below a foot link "
        "with <collision>, six revolute joints from the root, one each side of the trunk's x-z "
        "plane); add them (origin on the sole, z normal to it, x forward) and run init again");
  }

  // Joints: legs first, then the others in file order.
  std::vector<std::string> order = leg_joints(*u, sole[0]);
  for (const auto& j : leg_joints(*u, sole[1])) order.push_back(j);
  for (const auto& e : scan.joints) {
    const auto j = u->getJoint(e.name);
    if (j && actuated(*j) && std::find(order.begin(), order.end(), e.name) == order.end()) {
      order.push_back(e.name);
    }
  }

  // IMU: a massless frame fixed to the root, else the root.
  const auto root = u->getRoot();
  std::string imu = root->name;
  Eigen::Vector3d imu_rpy_deg = Eigen::Vector3d::Zero();
  for (const auto& j : root->child_joints) {
    const auto child = u->getLink(j->child_link_name);
    if (j->type == urdf::Joint::FIXED && child && !child->inertial && child != sole[0] &&
        child != sole[1]) {
      imu = child->name;
      // R_link_sensor = R_root_link^T (sensor along the trunk), as fixed-axis roll-pitch-yaw.
      const Eigen::Matrix3d R = origin(j->parent_to_joint_origin_transform).linear().transpose();
      const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
      const double roll = std::atan2(R(2, 1), R(2, 2));
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      imu_rpy_deg = Eigen::Vector3d(roll, pitch, yaw) * 180.0 / std::numbers::pi;
      imu_rpy_deg.array() += 0.0;  // no "-0.0" in the file
      break;
    }
  }

  std::ostringstream y;
  y.setf(std::ios::fixed);
  y.precision(1);
  y << "# capstep robot configuration written by `capstep init` from " << urdf_path << ".\n"
    << "# Everything below was guessed from the URDF: check each value against the robot\n"
    << "# (docs/your-robot.md). Keys: docs/model.md.\n"
    << "servo_rate_hz: 1000          # one bus per limb at 4.5 Mbps; 250 on a single bus\n"
    << "supply_voltage_v: 12.0\n\n"
    << "# Model order: the legs (hip to ankle, left then right), then the other joints in URDF "
       "order.\n"
    << "# Servo: the smallest model covering the URDF's effort and velocity limits (12 V "
       "ratings);\n"
    << "# IDs in this order, direction +1, zero offset 0: set them to the robot's wiring.\n"
    << "joints:\n";
  int id = 1;
  for (const auto& name : order) {
    const auto j = u->getJoint(name);
    const Servo s = guess_servo(*j);
    const char* model = servo_model_name(s.model);
    if (std::find(out.servo_models.begin(), out.servo_models.end(), model) ==
        out.servo_models.end()) {
      out.servo_models.emplace_back(model);
    }
    y << "  - {name: " << name << ", model: " << model << ", servos: [";
    for (int k = 0; k < s.count; ++k) {
      y << (k ? ", " : "") << "{id: " << id++ << ", direction: 1, zero_offset_deg: 0.0}";
    }
    y << "]";
    if (j->type == urdf::Joint::CONTINUOUS) y << ", limits_deg: [-180.0, 180.0]";
    y << "}";
    if (j->type == urdf::Joint::CONTINUOUS) {
      y << "  # continuous in the URDF: narrow to the range it may turn";
    }
    y << "\n";
  }
  y << "\n# Knees bent 40 deg, hip and ankle pitch -20 deg (signed by the axes), checked by "
       "capstep\n"
    << "# init: soles level and at one height, the CoM over the feet.\n"
    << "standing_pose_deg:" << (standing_pose_lines.empty() ? " {}" : "") << "\n";
  for (const auto& l : standing_pose_lines) y << "  " << l << "\n";
  y << "\n# The IMU board: "
    << (imu == root->name ? "the root link (no IMU frame in the URDF)"
                          : "the massless frame fixed to the root link")
    << ", assumed mounted along the trunk's axes.\n"
    << "imu:\n  link: " << imu << "\n  rpy_deg: [" << imu_rpy_deg.x() << ", " << imu_rpy_deg.y()
    << ", " << imu_rpy_deg.z() << "]\n"
    << "compass:\n  link: " << imu << "\n  rpy_deg: [" << imu_rpy_deg.x() << ", " << imu_rpy_deg.y()
    << ", " << imu_rpy_deg.z() << "]\n"
    << "  declination_deg: 0.0         # the local magnetic declination, east positive\n"
    << "  hard_iron: [0.0, 0.0, 0.0]\n\n"
    << "# The lowest massless frame under each foot, six joints from the root (+y: left).\n"
    << "soles:\n  left: " << sole[0]->name << "\n  right: " << sole[1]->name << "\n";

  // package:// meshes: where the packages are.
  std::vector<std::string> search;
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  const fs::path cfg_dir = fs::path(config_path).parent_path();
  for (const auto& l : all) {
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::MESH) continue;
      const std::string& f = static_cast<const urdf::Mesh&>(*c->geometry).filename;
      if (f.rfind("package://", 0) != 0) continue;
      const std::string pkg = f.substr(10, f.find('/', 10) - 10);
      const std::string r = package_root(pkg, urdf_dir, cfg_dir);
      if (r.empty()) {
        out.notes.push_back("package '" + pkg + "' not found above " + urdf_dir.string() +
                            ": set ROS_PACKAGE_PATH or mesh_search_path");
      } else if (std::find(search.begin(), search.end(), r) == search.end()) {
        search.push_back(r);
      }
    }
  }
  if (!search.empty()) {
    y << "\n# Folders holding the packages of package:// meshes (relative to this file).\n"
      << "mesh_search_path: [";
    for (std::size_t i = 0; i < search.size(); ++i) y << (i ? ", " : "") << search[i];
    y << "]\n";
  }
  y << "\n# Attitude estimator and kinematics: the shipped robot's values (docs/model.md).\n"
    << "estimator:\n  kp_acc: 1.0\n  ki_acc: 0.1\n  kp_acc_stepping: 0.1\n  ki_acc_stepping: 0.0\n"
    << "  acc_gate_m_s2: 1.5\n  kp_mag: 0.5\n"
    << "  ki_mag: 0.05\n  mag_gate: 0.5\n  bias_limit_rad_s: 0.1\n\n"
    << "kinematics:\n  support_hysteresis_m: 0.005\n  com_vel_filter_tau_s: 0.04\n";
  out.robot_yaml = y.str();
  return out;
}

}  // namespace capstep::control
