#include "sim/model_adapter.hpp"

#include <stdexcept>
#include <string>

namespace capstep::sim {
namespace {

Eigen::Isometry3d iso(const control::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = X.R;
  out.translation() = X.p;
  return out;
}

/// Adds a rigid part (mass m, CoM c, inertia Ic about c, all in body-link coordinates) to b.
void lump(BodySpec& b, double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  if (m <= 0.0) return;
  const double M = b.mass_kg + m;
  const Eigen::Vector3d com = (b.mass_kg * b.com_in_link + m * c) / M;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(mass *
                           (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  b.inertia_about_com_in_link =
      b.inertia_about_com_in_link + shift(b.mass_kg, b.com_in_link - com) + Ic + shift(m, c - com);
  b.com_in_link = com;
  b.mass_kg = M;
}

CollisionShape::Type shape_type(control::ShapeType t) {
  switch (t) {
    case control::ShapeType::box:
      return CollisionShape::Type::box;
    case control::ShapeType::cylinder:
      return CollisionShape::Type::cylinder;
    case control::ShapeType::sphere:
      return CollisionShape::Type::sphere;
  }
  return CollisionShape::Type::box;
}

}  // namespace

double servo_stall_current_a(control::ServoModel model, double supply_v) noexcept {
  double at_12v = 5.2;
  switch (model) {
    case control::ServoModel::mx106_2:
      at_12v = 5.2;
      break;
    case control::ServoModel::mx64_2:
      at_12v = 4.1;
      break;
    case control::ServoModel::mx28_2:
      at_12v = 1.4;
      break;
    case control::ServoModel::xm540_w270:
      at_12v = 4.4;  // e-manual: 10.6 N m at 12 V, 4.4 A
      break;
  }
  return at_12v * supply_v / 12.0;
}

double servo_reflected_inertia_kg_m2(control::ServoModel model) noexcept {
  // J_rotor G^2 with the e-manual's gear ratios (MX-106 225:1, MX-64 200:1, MX-28 193:1) and
  // rotor inertias typical of the coreless Maxon motors of their size (catalogue values of
  // 17-22 mm coreless motors: 0.3-1.0 g*cm^2); estimates, not measured on these servos.
  switch (model) {
    case control::ServoModel::mx106_2:
      return 0.8e-7 * 225.0 * 225.0;  // 4.1e-3
    case control::ServoModel::mx64_2:
      return 0.6e-7 * 200.0 * 200.0;  // 2.4e-3
    case control::ServoModel::mx28_2:
      return 0.3e-7 * 193.0 * 193.0;  // 1.1e-3
    case control::ServoModel::xm540_w270:
      return 0.8e-7 * 272.5 * 272.5;  // 5.9e-3, gear ratio 272.5:1 (e-manual), MX-106-size rotor
  }
  return 0.0;
}

RobotDescription describe_robot(const control::RobotModel& model) {
  RobotDescription r;
  const std::size_t nl = model.link_count();
  std::vector<int> body_of_link(nl, -1);
  std::vector<Eigen::Isometry3d> X_body_link(nl, Eigen::Isometry3d::Identity());
  r.joints.resize(model.dof());
  const double supply_v = model.config().supply_voltage_v;

  for (std::size_t i = 0; i < nl; ++i) {
    const control::Link& link = model.link(i);
    int body = -1;
    if (link.parent < 0) {
      body = 0;
      r.bodies.emplace_back();
      r.bodies[0].name = link.name;
    } else {
      const control::Joint& jt = model.joint(static_cast<std::size_t>(link.parent_joint));
      const auto parent = static_cast<std::size_t>(link.parent);
      if (jt.type == control::JointType::fixed) {
        body = body_of_link[parent];
        X_body_link[i] = X_body_link[parent] * iso(jt.X_parent_child_zero);
      } else {
        body = static_cast<int>(r.bodies.size());
        BodySpec b;
        b.name = link.name;
        b.parent = body_of_link[parent];
        r.bodies.push_back(b);
        HingeSpec& h = r.joints[static_cast<std::size_t>(jt.q_index)];
        h.name = jt.name;
        h.parent_body = body_of_link[parent];
        h.child_body = body;
        h.X_parent_joint = X_body_link[parent] * iso(jt.X_parent_child_zero);
        h.axis_in_joint = jt.axis_in_child;
        h.lower_rad = jt.lower_rad;
        h.upper_rad = jt.upper_rad;
        const auto count = static_cast<int>(jt.servo.count);
        h.servo.model = control::servo_model_name(jt.servo.model);
        h.servo.parallel_count = count;
        h.servo.stall_torque_nm = count * jt.servo.stall_torque_nm;
        h.servo.no_load_speed_rad_s = jt.servo.no_load_speed_rad_s;
        h.servo.stall_current_a = count * servo_stall_current_a(jt.servo.model, supply_v);
        h.servo.supply_voltage_v = supply_v;
        h.servo.reflected_inertia_kg_m2 = count * servo_reflected_inertia_kg_m2(jt.servo.model);
      }
    }
    body_of_link[i] = body;
    BodySpec& b = r.bodies[static_cast<std::size_t>(body)];
    const Eigen::Isometry3d& X = X_body_link[i];
    lump(b, link.mass, X * link.com_in_link,
         X.linear() * link.inertia_about_com_in_link * X.linear().transpose());
    for (std::uint32_t s = 0; s < link.shape_count; ++s) {
      const control::CollisionShape& cs = link.shapes[s];
      CollisionShape shape;
      shape.type = shape_type(cs.type);
      shape.size = cs.size;
      shape.X_link_shape = X * iso(cs.X_link_shape);
      b.shapes.push_back(shape);
    }
  }
  for (const BodySpec& b : r.bodies) {
    if (!(b.mass_kg > 0.0)) {
      throw std::invalid_argument("sim: body '" + b.name +
                                  "' has no mass after lumping its fixed links; give the URDF link "
                                  "an <inertial>");
    }
  }
  for (const control::Foot f : {control::Foot::left, control::Foot::right}) {
    const int sole = model.sole_link(f);
    if (sole < 0) throw std::invalid_argument("sim: the robot model has no sole frame");
    r.bodies[static_cast<std::size_t>(body_of_link[static_cast<std::size_t>(sole)])].is_foot = true;
  }
  const int imu_link = model.imu().link;
  if (imu_link < 0) throw std::invalid_argument("sim: the robot model has no IMU link");
  r.imu_body = body_of_link[static_cast<std::size_t>(imu_link)];
  r.X_imu_link_imu = X_body_link[static_cast<std::size_t>(imu_link)];
  r.X_imu_link_imu.linear() = r.X_imu_link_imu.linear() * model.imu().R_link_sensor;
  for (const control::Foot f : {control::Foot::left, control::Foot::right})
    r.leg_joints[static_cast<std::size_t>(f)] = model.leg_joints(f);
  r.standing_q_rad.assign(model.standing_pose().begin(),
                          model.standing_pose().begin() + static_cast<long>(model.dof()));
  r.validate();
  return r;
}

}  // namespace capstep::sim
