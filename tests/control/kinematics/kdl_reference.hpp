#pragma once
// orocos-kdl reference for capstep's kinematics (tests and benchmarks only). The tree comes from the
// same URDF through kdl_parser, with a massless dummy root added in front of the trunk because KDL
// drops a root link's inertia. Work is done in KDL's fastest way for whole-body FK + CoM: one pass
// over the tree's segments in a precomputed parent-before-child order (no per-segment map lookups,
// no solver call per link), using Segment::pose(q) and KDL::Frame products; velocities with
// KDL::FrameVel and Segment::twist(q, qdot) as ChainFkSolverVel_recursive does.
#include <kdl/frames.hpp>
#include <kdl/framevel.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/model/robot_model.hpp"

namespace capstep::control::test {

struct KdlReference {
  struct Item {
    const KDL::Segment* segment = nullptr;
    int parent = -1;        // index into items, -1 = the dummy root (identity = trunk frame)
    int q_index = -1;       // capstep joint index, -1 for fixed
    double mass = 0.0;
    KDL::Vector cog;        // in the segment's tip (link) frame
    std::string link;
  };
  KDL::Tree tree;
  std::vector<Item> items;   // parent before child
  double total_mass = 0.0;
  // Scratch (sized once).
  std::vector<KDL::Frame> frames;
  std::vector<KDL::FrameVel> frame_vels;
  std::vector<double> q;
  std::vector<double> dq;

  KdlReference(const std::string& urdf_xml, const RobotModel& model) {
    // Dummy root so the trunk keeps its inertia in KDL.
    std::string xml = urdf_xml;
    const std::string marker = "</robot>";
    xml.replace(xml.rfind(marker), marker.size(),
                "  <link name=\"kdl_dummy_root\"/>\n  <joint name=\"kdl_dummy_joint\" type=\"fixed\">\n"
                "    <parent link=\"kdl_dummy_root\"/>\n    <child link=\"" + model.link(0).name +
                "\"/>\n  </joint>\n</robot>");
    if (!kdl_parser::treeFromString(xml, tree)) throw std::runtime_error("kdl_parser failed");
    const auto& segs = tree.getSegments();
    // Depth-first from the dummy root.
    std::vector<std::pair<const KDL::TreeElement*, int>> stack;
    stack.emplace_back(&segs.at("kdl_dummy_root"), -1);
    while (!stack.empty()) {
      auto [el, parent] = stack.back();
      stack.pop_back();
      int self = parent;
      if (el->segment.getName() != "kdl_dummy_root") {
        Item it;
        it.segment = &el->segment;
        it.parent = parent;
        it.link = el->segment.getName();
        if (el->segment.getJoint().getType() != KDL::Joint::None) {
          it.q_index = model.find_joint(el->segment.getJoint().getName());
          if (it.q_index < 0) throw std::runtime_error("KDL joint not in model");
        }
        it.mass = el->segment.getInertia().getMass();
        it.cog = el->segment.getInertia().getCOG();
        total_mass += it.mass;
        items.push_back(it);
        self = static_cast<int>(items.size()) - 1;
      }
      for (const auto& child : el->children) stack.emplace_back(&child->second, self);
    }
    frames.resize(items.size());
    frames_rec.resize(items.size() + 1);
    kdl_q_nr.assign(model.dof(), 0);
    for (const auto& [name, el] : segs) {
      if (el.segment.getJoint().getType() != KDL::Joint::None) {
        kdl_q_nr[static_cast<std::size_t>(model.find_joint(el.segment.getJoint().getName()))] = el.q_nr;
      }
    }
    frame_vels.resize(items.size());
    q.assign(model.dof(), 0.0);
    dq.assign(model.dof(), 0.0);
  }

  int index_of(const std::string& link) const {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].link == link) return static_cast<int>(i);
    }
    return -1;
  }

  // The textbook recursion over KDL::Tree (children through TreeElement::children, joint values
  // through TreeElement::q_nr), frames stored in DFS order; slower than fk_com (pointer chasing),
  // kept for comparison. q_kdl is indexed by KDL's q_nr (see to_kdl_order).
  KDL::Vector fk_com_tree_recursive(const KDL::JntArray& q_kdl) {
    KDL::Vector sum = KDL::Vector::Zero();
    std::size_t next = 0;
    recurse(tree.getRootSegment(), KDL::Frame::Identity(), q_kdl, sum, next);
    return sum / total_mass;
  }
  // Our joint order -> KDL's q_nr order.
  void to_kdl_order(const double* qv, KDL::JntArray& q_kdl) const {
    for (std::size_t j = 0; j < kdl_q_nr.size(); ++j) q_kdl(kdl_q_nr[j]) = qv[j];
  }
  std::vector<unsigned> kdl_q_nr;  // per capstep joint

  void recurse(KDL::SegmentMap::const_iterator it, const KDL::Frame& parent, const KDL::JntArray& q_kdl,
               KDL::Vector& sum, std::size_t& next) {
    const KDL::TreeElement& el = it->second;
    const KDL::Segment& seg = el.segment;
    const double qi = seg.getJoint().getType() != KDL::Joint::None ? q_kdl(el.q_nr) : 0.0;
    const KDL::Frame f = parent * seg.pose(qi);
    frames_rec[next++] = f;
    const KDL::RigidBodyInertia& I = seg.getInertia();
    sum += I.getMass() * (f * I.getCOG());
    for (const auto& child : el.children) recurse(child, f, q_kdl, sum, next);
  }
  std::vector<KDL::Frame> frames_rec;

  // FK of all segments + CoM in the trunk frame.
  KDL::Vector fk_com(const double* qv) {
    KDL::Vector sum = KDL::Vector::Zero();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Item& it = items[i];
      const double qi = it.q_index >= 0 ? qv[it.q_index] : 0.0;
      const KDL::Frame local = it.segment->pose(qi);
      frames[i] = it.parent < 0 ? local : frames[static_cast<std::size_t>(it.parent)] * local;
      sum += it.mass * (frames[i] * it.cog);
    }
    return sum / total_mass;
  }

  // FK with velocities + CoM and CoM velocity in the trunk frame (trunk at rest).
  void fk_com_vel(const double* qv, const double* dqv, KDL::Vector& com, KDL::Vector& com_vel) {
    KDL::Vector sum = KDL::Vector::Zero(), sum_v = KDL::Vector::Zero();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Item& it = items[i];
      const double qi = it.q_index >= 0 ? qv[it.q_index] : 0.0;
      const double dqi = it.q_index >= 0 ? dqv[it.q_index] : 0.0;
      const KDL::FrameVel local(it.segment->pose(qi), it.segment->twist(qi, dqi));
      frame_vels[i] = it.parent < 0 ? local : frame_vels[static_cast<std::size_t>(it.parent)] * local;
      const KDL::FrameVel& f = frame_vels[i];
      const KDL::Vector r = f.M.R * it.cog;
      sum += it.mass * (f.p.p + r);
      sum_v += it.mass * (f.p.v + f.M.w * r);
    }
    com = sum / total_mass;
    com_vel = sum_v / total_mass;
  }
};

}  // namespace capstep::control::test
