#include "sim/world.hpp"

#include "sim/ode_runtime.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace capstep::sim {
namespace {

void to_ode(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0.0;
  }
}

Eigen::Matrix3d from_ode(const dReal* R) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = R[4 * r + c];
  }
  return m;
}

Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

/// Lowest world z over a shape's surface (exact for all four primitive types).
double lowest_z(const CollisionShape& s, const Eigen::Isometry3d& X_world_shape) {
  const Eigen::Matrix3d& R = X_world_shape.linear();
  const double cz = X_world_shape.translation().z();
  switch (s.type) {
    case CollisionShape::Type::box:
      return cz - 0.5 * (std::abs(R(2, 0)) * s.size(0) + std::abs(R(2, 1)) * s.size(1) +
                         std::abs(R(2, 2)) * s.size(2));
    case CollisionShape::Type::sphere:
      return cz - s.size(0);
    case CollisionShape::Type::capsule:
      return cz - 0.5 * s.size(1) * std::abs(R(2, 2)) - s.size(0);
    case CollisionShape::Type::cylinder: {
      const double horiz = std::sqrt(std::max(0.0, 1.0 - R(2, 2) * R(2, 2)));
      return cz - 0.5 * s.size(1) * std::abs(R(2, 2)) - s.size(0) * horiz;
    }
  }
  return cz;
}

/// Radius of a sphere about the shape's origin that contains the shape.
double bounding_radius(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::box:
      return 0.5 * s.size.norm();
    case CollisionShape::Type::sphere:
      return s.size(0);
    case CollisionShape::Type::capsule:
      return 0.5 * s.size(1) + s.size(0);
    case CollisionShape::Type::cylinder:
      return std::hypot(s.size(0), 0.5 * s.size(1));
  }
  return 0.0;
}

}  // namespace

World::World(const RobotDescription& robot, const PhysicsConfig& physics,
             const ContactConfig& contact)
    : robot_(robot), physics_(physics), contact_cfg_(contact) {
  robot_.validate();
  ensure_ode_ready();
  total_mass_ = robot_.total_mass_kg();

  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0.0, 0.0, -physics_.gravity_m_s2);
  dWorldSetERP(world_, physics_.erp);
  dWorldSetCFM(world_, physics_.cfm);
  dWorldSetContactSurfaceLayer(world_, contact_cfg_.surface_layer_m);
  dWorldSetContactMaxCorrectingVel(world_, contact_cfg_.max_correcting_vel_m_s);
  dWorldSetQuickStepNumIterations(world_, physics_.iterations);
  dWorldSetQuickStepW(world_, physics_.sor);
  dWorldSetAutoDisableFlag(world_, 0);
  random_.fixed_order = physics_.constraint_order == ConstraintOrder::fixed;
  // Each world its own threading implementation: the shared default one crashes ODE 0.16.2 in
  // WaitWakeup() when two worlds step in two threads.
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
  space_ = dSimpleSpaceCreate(nullptr);
  ground_ = dCreatePlane(space_, 0.0, 0.0, 1.0, 0.0);
  contact_group_ = dJointGroupCreate(0);

  // Bodies at the zero pose (root at the origin); moved by place() later.
  const auto X0 = link_poses(robot_, nullptr, Eigen::Isometry3d::Identity());
  const std::size_t n = robot_.bodies.size();
  bodies_.resize(n);
  foot_of_body_.assign(n, -1);
  for (std::size_t b = 0; b < n; ++b) {
    const BodySpec& spec = robot_.bodies[b];
    dBodyID body = dBodyCreate(world_);
    dMass m;
    // The servos' reflected rotor inertia J (ServoSpec), added to the link each one drives. About
    // the hinge axis that is the rotor turning with the joint. It is added about the other two
    // axes too, which the real rotor does not do: QuickStep converges poorly on a 0.05 kg ankle
    // link with 4e-3 kg*m^2 about one axis only (standing, the CoM crept 41 mm in 30 s against
    // 0.9 mm; docs/simulation.md). J is 1-3 % of a leg's inertia about the hip.
    Eigen::Matrix3d I = spec.inertia_about_com_in_link;
    for (const HingeSpec& h : robot_.joints) {
      if (h.child_body == static_cast<int>(b)) {
        I += h.servo.reflected_inertia_kg_m2 * Eigen::Matrix3d::Identity();
      }
    }
    dMassSetParameters(&m, spec.mass_kg, 0.0, 0.0, 0.0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                       I(1, 2));
    if (dMassCheck(&m) == 0) {
      throw std::invalid_argument("robot description: body '" + spec.name +
                                  "': ODE rejects its mass parameters");
    }
    dBodySetMass(body, &m);
    dBodySetGyroscopicMode(body, 1);
    bodies_[b] = body;
    if (spec.is_foot) {
      if (feet_.size() >= kMaxFeet) {
        throw std::invalid_argument("robot description: more than 4 foot bodies");
      }
      foot_of_body_[b] = static_cast<int>(feet_.size());
      feet_.push_back(static_cast<int>(b));
    }
    for (const CollisionShape& s : spec.shapes) {
      dGeomID g = nullptr;
      switch (s.type) {
        case CollisionShape::Type::box:
          g = dCreateBox(nullptr, s.size(0), s.size(1), s.size(2));
          break;
        case CollisionShape::Type::sphere:
          g = dCreateSphere(nullptr, s.size(0));
          break;
        case CollisionShape::Type::capsule:
          g = dCreateCapsule(nullptr, s.size(0), s.size(1));
          break;
        case CollisionShape::Type::cylinder:
          g = dCreateCylinder(nullptr, s.size(0), s.size(1));
          break;
      }
      dGeomSetBody(g, body);
      const Eigen::Vector3d off = s.X_link_shape.translation() - spec.com_in_link;
      dGeomSetOffsetPosition(g, off.x(), off.y(), off.z());
      dMatrix3 R;
      to_ode(s.X_link_shape.linear(), R);
      dGeomSetOffsetRotation(g, R);
      geoms_.push_back(g);
      geom_body_.push_back(static_cast<int>(b));
      geom_reach_.push_back(off.norm() + bounding_radius(s));
    }
  }
  place(nullptr, Eigen::Isometry3d::Identity());

  // Hinges at the zero pose: ODE stores the relative rotation now, so angle 0 == URDF zero.
  // Attached (child, parent) so ODE's angle and rate are the URDF q and dq and a positive
  // torque turns the child positively about the axis.
  joints_.resize(robot_.joints.size());
  for (std::size_t j = 0; j < robot_.joints.size(); ++j) {
    const HingeSpec& h = robot_.joints[j];
    const Eigen::Isometry3d X_world_joint =
        X0[static_cast<std::size_t>(h.parent_body)] * h.X_parent_joint;
    const Eigen::Vector3d a = X_world_joint.linear() * h.axis_in_joint;
    const Eigen::Vector3d p = X_world_joint.translation();
    dJointID jt = dJointCreateHinge(world_, nullptr);
    dJointAttach(jt, bodies_[static_cast<std::size_t>(h.child_body)],
                 bodies_[static_cast<std::size_t>(h.parent_body)]);
    dJointSetHingeAnchor(jt, p.x(), p.y(), p.z());
    dJointSetHingeAxis(jt, a.x(), a.y(), a.z());
    // No hinge stops: a servo joint has no hard stop inside its range, the URDF limits are the
    // servos' position limits (addr 48/52), enforced on the goal (Simulation). Stops would also
    // make ODE compute every hinge angle twice per step.
    joints_[j] = jt;
    const double angle = dJointGetHingeAngle(jt);
    if (std::abs(angle) > 1e-9) {
      throw std::logic_error("sim world: joint '" + h.name + "' reads " + std::to_string(angle) +
                             " rad at the zero pose (hinge frame set-up is wrong)");
    }
  }

  q_rad_.assign(joints_.size(), 0.0);
  dq_rad_s_.assign(joints_.size(), 0.0);
  read_joints();

  if (robot_.fixed_root) {
    root_weld_ = dJointCreateFixed(world_, nullptr);
    dJointAttach(root_weld_, bodies_[0], nullptr);
    dJointSetFixed(root_weld_);
  }

  // Contacts: soft ERP/CFM from a per-point spring kp and damper kd at step h.
  const double h = physics_.step_s;
  const double kp = contact_cfg_.stiffness_n_m;
  const double kd = contact_cfg_.damping_n_s_m;
  surface_.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
  surface_.mu = contact_cfg_.friction_mu;
  surface_.soft_erp = h * kp / (h * kp + kd);
  surface_.soft_cfm = 1.0 / (h * kp + kd);
  const std::size_t max_points =
      geoms_.size() * static_cast<std::size_t>(contact_cfg_.max_per_geom);
  contact_scratch_.resize(static_cast<std::size_t>(contact_cfg_.max_per_geom));
  for (std::size_t a = 0; a < geoms_.size(); ++a) {
    for (std::size_t b = a + 1; b < geoms_.size(); ++b) {
      const int fa = foot_of_body_[static_cast<std::size_t>(geom_body_[a])];
      const int fb = foot_of_body_[static_cast<std::size_t>(geom_body_[b])];
      if (fa >= 0 && fb >= 0 && fa != fb) foot_geom_pairs_.push_back({a, b});
    }
  }
  feedback_.resize(max_points);
  feedback_foot_.resize(max_points);
}

World::~World() {
  if (world_ != nullptr) {
    dJointGroupDestroy(contact_group_);
    for (dGeomID g : geoms_) dGeomDestroy(g);
    dSpaceDestroy(space_);  // destroys the ground plane with it
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);
    dThreadingFreeImplementation(threading_);
  }
}

void World::place(const double* q_rad, const Eigen::Isometry3d& X_world_root) {
  // Preallocated buffers: a reset after a fall happens inside the control loop.
  link_poses(robot_, q_rad, X_world_root, pose_scratch_, joint_scratch_);
  const auto& X = pose_scratch_;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Eigen::Vector3d c = X[b] * robot_.bodies[b].com_in_link;
    dBodySetPosition(bodies_[b], c.x(), c.y(), c.z());
    dMatrix3 R;
    to_ode(X[b].linear(), R);
    dBodySetRotation(bodies_[b], R);
    dBodySetLinearVel(bodies_[b], 0.0, 0.0, 0.0);
    dBodySetAngularVel(bodies_[b], 0.0, 0.0, 0.0);
    dBodySetForce(bodies_[b], 0.0, 0.0, 0.0);
    dBodySetTorque(bodies_[b], 0.0, 0.0, 0.0);
  }
  dJointGroupEmpty(contact_group_);
  contacts_ = ContactSummary{};
  if (root_weld_ != nullptr) dJointSetFixed(root_weld_);
  read_joints();
}

void World::read_joints() noexcept {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    q_rad_[j] = dJointGetHingeAngle(joints_[j]);
    dq_rad_s_[j] = dJointGetHingeAngleRate(joints_[j]);
  }
}

void World::place_on_ground(const double* q_rad) {
  place_on_ground(q_rad, Eigen::Matrix3d::Identity());
}

void World::place_on_ground(const double* q_rad, const Eigen::Matrix3d& R_world_root) {
  if (robot_.fixed_root) {
    place(q_rad, Eigen::Isometry3d::Identity());  // a rig stays where it is welded
    return;
  }
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.linear() = R_world_root;
  link_poses(robot_, q_rad, turned, ground_scratch_, joint_scratch_);
  const auto& X = ground_scratch_;
  double zmin = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < X.size(); ++b) {
    for (const CollisionShape& s : robot_.bodies[b].shapes) {
      zmin = std::min(zmin, lowest_z(s, X[b] * s.X_link_shape));
    }
  }
  if (!std::isfinite(zmin)) zmin = 0.0;
  Eigen::Isometry3d root = turned;
  root.translation().z() = -zmin;
  place(q_rad, root);
}

void World::set_motor(std::size_t j, double vel_rad_s, double fmax_nm, double cfm) noexcept {
  dJointSetHingeParam(joints_[j], dParamVel, vel_rad_s);
  dJointSetHingeParam(joints_[j], dParamFMax, fmax_nm);
  dJointSetHingeParam(joints_[j], dParamCFM, cfm);
}

void World::add_torque(std::size_t j, double tau_nm) noexcept {
  dJointAddHingeTorque(joints_[j], tau_nm);
}

double World::motor_cfm_for_damping(double b_nm_s_rad) const noexcept {
  // ODE adds cfm/h to the diagonal and c/h to the right-hand side, so the motor row ends as
  // rate_new = vel - cfm * tau, i.e. tau = (vel - rate_new) / cfm.
  return b_nm_s_rad > 0.0 ? 1.0 / b_nm_s_rad : 1e9;
}

void World::add_velocity(std::size_t body, const Eigen::Vector3d& dv) noexcept {
  const dReal* v = dBodyGetLinearVel(bodies_[body]);
  dBodySetLinearVel(bodies_[body], v[0] + dv.x(), v[1] + dv.y(), v[2] + dv.z());
}

void World::add_force_at_com(std::size_t body, const Eigen::Vector3d& f) noexcept {
  dBodyAddForce(bodies_[body], f.x(), f.y(), f.z());
}

dJointID World::add_contact(const dContactGeom& geom, dBodyID a, dBodyID b) noexcept {
  dContact c{};
  c.surface = surface_;
  c.geom = geom;
  dJointID cj = dJointCreateContact(world_, contact_group_, &c);
  dJointAttach(cj, a, b);
  return cj;
}

void World::collide() noexcept {
  dJointGroupEmpty(contact_group_);
  contacts_ = ContactSummary{};
  feedback_used_ = 0;
  const int max_per_geom = contact_cfg_.max_per_geom;
  for (std::size_t g = 0; g < geoms_.size(); ++g) {
    // A geom whose bounding sphere is wholly above the plane z = 0 cannot touch it: skipping
    // it skips no contact (most of the robot, most of the time).
    const dReal* origin = dBodyGetPosition(bodies_[static_cast<std::size_t>(geom_body_[g])]);
    if (origin[2] - geom_reach_[g] > 1e-9) continue;
    const int n =
        dCollide(geoms_[g], ground_, max_per_geom, contact_scratch_.data(), sizeof(dContactGeom));
    const auto b = static_cast<std::size_t>(geom_body_[g]);
    const int foot = foot_of_body_[b];
    for (int k = 0; k < n; ++k) {
      dJointID cj = add_contact(contact_scratch_[static_cast<std::size_t>(k)], bodies_[b], nullptr);
      if (feedback_used_ < feedback_.size()) {
        dJointSetFeedback(cj, &feedback_[feedback_used_]);
        feedback_foot_[feedback_used_] = foot;
        ++feedback_used_;
      }
      if (foot >= 0) {
        ++contacts_.foot_points;
        ++contacts_.points_per_foot[static_cast<std::size_t>(foot)];
      } else {
        ++contacts_.other_points;
      }
    }
  }
  if (!contact_cfg_.feet_collide) return;
  for (const auto& [ga, gb] : foot_geom_pairs_) {
    const auto ba = static_cast<std::size_t>(geom_body_[ga]);
    const auto bb = static_cast<std::size_t>(geom_body_[gb]);
    const Eigen::Vector3d d = vec(dBodyGetPosition(bodies_[ba])) - vec(dBodyGetPosition(bodies_[bb]));
    if (d.norm() > geom_reach_[ga] + geom_reach_[gb]) continue;  // bounding spheres apart
    const int n = dCollide(geoms_[ga], geoms_[gb], max_per_geom, contact_scratch_.data(),
                           sizeof(dContactGeom));
    for (int k = 0; k < n; ++k) {
      // The body order is the geoms' order, which dCollide's normal refers to.
      add_contact(contact_scratch_[static_cast<std::size_t>(k)], bodies_[ba], bodies_[bb]);
      ++contacts_.foot_foot_points;
    }
  }
}

void World::step() noexcept {
  if (!ensure_ode_ready_noexcept()) return;  // ODE refused this thread: nothing can step
  const OdeRandomScope random_scope(random_);  // QuickStep's reordering draws from this world
  collide();
  if (physics_.solver == Solver::quickstep) {
    dWorldQuickStep(world_, physics_.step_s);
  } else {
    dWorldStep(world_, physics_.step_s);
  }
  for (auto& f : contacts_.force_on_foot) f.setZero();
  for (std::size_t i = 0; i < feedback_used_; ++i) {
    const int foot = feedback_foot_[i];
    if (foot >= 0) contacts_.force_on_foot[static_cast<std::size_t>(foot)] += vec(feedback_[i].f1);
  }
  read_joints();
  time_s_ += physics_.step_s;
}

Eigen::Isometry3d World::link_pose(std::size_t b) const noexcept {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = from_ode(dBodyGetRotation(bodies_[b]));
  X.translation() = vec(dBodyGetPosition(bodies_[b])) - X.linear() * robot_.bodies[b].com_in_link;
  return X;
}

Eigen::Vector3d World::body_com(std::size_t b) const noexcept {
  return vec(dBodyGetPosition(bodies_[b]));
}

Eigen::Vector3d World::body_com_velocity(std::size_t b) const noexcept {
  return vec(dBodyGetLinearVel(bodies_[b]));
}

Eigen::Vector3d World::body_angular_velocity(std::size_t b) const noexcept {
  return vec(dBodyGetAngularVel(bodies_[b]));
}

Eigen::Vector3d World::point_velocity(std::size_t b, const Eigen::Vector3d& p) const noexcept {
  const Eigen::Vector3d w = link_pose(b) * p;
  dVector3 v;
  dBodyGetPointVel(bodies_[b], w.x(), w.y(), w.z(), v);
  return vec(v);
}

Eigen::Vector3d World::com() const noexcept {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < bodies_.size(); ++b) c += body_mass(b) * body_com(b);
  return c / total_mass_;
}

Eigen::Vector3d World::linear_momentum() const noexcept {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < bodies_.size(); ++b) p += body_mass(b) * body_com_velocity(b);
  return p;
}

Eigen::Vector3d World::com_velocity() const noexcept { return linear_momentum() / total_mass_; }

}  // namespace capstep::sim
