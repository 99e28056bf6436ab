// What a lab's own URDF brings: continuous joints (limits from the robot config), mesh collision
// geometry (relative, package:// through the config's search path or ROS_PACKAGE_PATH), feet
// that must collide, and errors naming the file, the line and the fix. On the second robot
// (tests/models) and edits of it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "control/model/robot_model.hpp"
#include "tests/control/model/text_edits.hpp"
#include "tests/models/kidsize_paths.hpp"

namespace capstep::control {
namespace {

namespace fs = std::filesystem;
using test::line_of;
using test::replace_once;
using test::slurp;

const std::string kUrdf = slurp(test::kKidsizeUrdf);
const std::string kYaml = slurp(test::kKidsizeRobotYaml);

// Replaces `from` inside the <collision> of `link` (the visual keeps its mesh).
std::string in_collision(std::string s, const std::string& link, const std::string& from,
                         const std::string& to) {
  const auto at = s.find("<collision>", s.find("<link name=\"" + link + "\">"));
  const auto pos = s.find(from, at);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not found";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// ":<line>:" (the line of an error, not a prefix of a longer number).
std::string colon_line(int line) { return test::colon_line(line) + ":"; }

// Writes the texts next to the shipped files (so relative and package:// paths resolve the same)
// and loads them; returns the error ("" if it loaded).
// A copy of the second robot's package in the temporary folder (once per process), where the
// tests write their edited files: relative and package:// paths resolve there as they do in the
// source tree, and the source tree is left alone.
const fs::path& package_copy() {
  struct Copy {
    fs::path root = fs::temp_directory_path() / ("capstep_kidsize_" + std::to_string(getpid()));
    fs::path package = root / "kidsize_description";
    Copy() {
      fs::remove_all(root);
      fs::create_directories(root);
      fs::copy(test::kKidsizeDir, package, fs::copy_options::recursive);
    }
    ~Copy() { fs::remove_all(root); }
  };
  static const Copy copy;
  return copy.package;
}

// Writes the texts into the package copy and loads them; returns the error ("" if it loaded).
std::string load_error(const std::string& urdf, const std::string& yaml,
                       RobotModel* out = nullptr) {
  const fs::path u = package_copy() / "urdf" / "edited.urdf";
  const fs::path y = package_copy() / "config" / "edited.yaml";
  std::ofstream(u) << urdf;
  std::ofstream(y) << yaml;
  std::string err;
  try {
    RobotModel m = RobotModel::load(u.string(), y.string());
    if (out != nullptr) *out = std::move(m);
  } catch (const std::runtime_error& e) {
    err = e.what();
  }
  return err;
}

TEST(AnyRobotModel, TheSecondRobotLoads) {
  const RobotModel m = RobotModel::load(test::kKidsizeUrdf, test::kKidsizeRobotYaml);
  EXPECT_EQ(m.dof(), 18u);
  EXPECT_NEAR(m.total_mass(), 3.3, 1e-12);
  // Continuous hip yaw: the config's limits.
  const Joint& yaw = m.joint(m.joint_index("l_hip_yaw_joint"));
  EXPECT_EQ(yaw.type, JointType::revolute);
  EXPECT_NEAR(yaw.lower_rad, -45.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(yaw.upper_rad, 45.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(yaw.effort_nm, 6.0, 1e-9);
}

// The generator's foot plate: 0.12 x 0.07 x 0.01 m, centred 15 mm ahead of the ankle with its
// bottom on the sole, 32 mm below the ankle; one foot's mesh path relative to the URDF, the
// other's through package:// and the config's mesh_search_path.
TEST(AnyRobotModel, MeshFeetBecomeTheirBoundingBoxes) {
  const RobotModel m = RobotModel::load(test::kKidsizeUrdf, test::kKidsizeRobotYaml);
  for (const char* foot : {"l_foot_link", "r_foot_link"}) {
    const Link& l = m.link(m.link_index(foot));
    ASSERT_EQ(l.shape_count, 1u) << foot;
    const CollisionShape& s = l.shapes[0];
    EXPECT_EQ(s.type, ShapeType::box);
    EXPECT_NEAR(s.size.x(), 0.12, 1e-7) << foot;  // the STL stores floats
    EXPECT_NEAR(s.size.y(), 0.07, 1e-7) << foot;
    EXPECT_NEAR(s.size.z(), 0.01, 1e-7) << foot;
    EXPECT_NEAR(s.X_link_shape.p.x(), 0.015, 1e-7) << foot;
    EXPECT_NEAR(s.X_link_shape.p.z(), -0.032 + 0.005, 1e-7) << foot;
  }
}

// The foot plate as a COLLADA file in millimetres with <up_axis>Z_UP: read as rviz and MoveIt read
// it (the unit applies; assimp's rotation to y-up does not), the same box as the STL's.
std::string collada_plate_mm() {
  std::ostringstream pos;
  for (const double x : {-45.0, 75.0})
    for (const double y : {-35.0, 35.0})
      for (const double z : {-32.0, -22.0}) pos << x << ' ' << y << ' ' << z << ' ';
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="plate"><mesh>
    <source id="p"><float_array id="pa" count="24">)" +
         pos.str() + R"(</float_array>
      <technique_common><accessor source="#pa" count="8" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/>
      <p>0 1 3 0 3 2 4 6 7 4 7 5 0 4 5 0 5 1 2 3 7 2 7 6 0 2 6 0 6 4 1 5 7 1 7 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#plate"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

TEST(AnyRobotModel, ColladaMeshesKeepTheirAxesAndTakeTheirUnit) {
  const fs::path dae =
      package_copy() / "meshes" / "plate.dae";
  std::ofstream(dae) << collada_plate_mm();
  const std::string urdf = in_collision(kUrdf, "l_foot_link", "../meshes/foot.stl",
                                        "../meshes/" + dae.filename().string());
  RobotModel m;
  const std::string e = load_error(urdf, kYaml, &m);
  fs::remove(dae);
  ASSERT_EQ(e, "");
  const CollisionShape& s = m.link(m.link_index("l_foot_link")).shapes[0];
  EXPECT_NEAR(s.size.x(), 0.12, 1e-7);
  EXPECT_NEAR(s.size.y(), 0.07, 1e-7);
  EXPECT_NEAR(s.size.z(), 0.01, 1e-7);
  EXPECT_NEAR(s.X_link_shape.p.x(), 0.015, 1e-7);
  EXPECT_NEAR(s.X_link_shape.p.z(), -0.027, 1e-7);
}

TEST(AnyRobotModel, MeshScaleIsApplied) {
  const std::string urdf =
      in_collision(kUrdf, "l_foot_link", "filename=\"../meshes/foot.stl\" scale=\"1 1 1\"",
                   "filename=\"../meshes/foot.stl\" scale=\"2 1 0.5\"");
  RobotModel m;
  ASSERT_EQ(load_error(urdf, kYaml, &m), "");
  const Link& l = m.link(m.link_index("l_foot_link"));
  EXPECT_NEAR(l.shapes[0].size.x(), 0.24, 1e-7);
  EXPECT_NEAR(l.shapes[0].size.z(), 0.005, 1e-7);
}

TEST(AnyRobotModel, PackagePathsResolveThroughRosPackagePath) {
  // Without the config's search path, package:// falls back to ROS_PACKAGE_PATH.
  const std::string yaml = replace_once(kYaml, "mesh_search_path: [../..]\n", "");
  const char* old = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved = old ? old : "";
  unsetenv("ROS_PACKAGE_PATH");
  const std::string e = load_error(kUrdf, yaml);
  EXPECT_NE(e.find(colon_line(line_of(kUrdf, "<link name=\"r_foot_link\">"))), std::string::npos)
      << e;
  EXPECT_NE(e.find("collision mesh 'package://kidsize_description/meshes/foot.stl' not found"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("mesh_search_path"), std::string::npos) << e;
  EXPECT_NE(e.find("ROS_PACKAGE_PATH"), std::string::npos) << e;
  setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + package_copy().parent_path().string()).c_str(), 1);
  EXPECT_EQ(load_error(kUrdf, yaml), "");
  if (old) {
    setenv("ROS_PACKAGE_PATH", saved.c_str(), 1);
  } else {
    unsetenv("ROS_PACKAGE_PATH");
  }
}

TEST(AnyRobotModel, MissingMeshNamesTheLinkLineAndThePathsTried) {
  const std::string urdf =
      in_collision(kUrdf, "l_foot_link", "../meshes/foot.stl", "../meshes/nofoot.stl");
  const std::string e = load_error(urdf, kYaml);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<link name=\"l_foot_link\">"))), std::string::npos)
      << e;
  EXPECT_NE(e.find("link 'l_foot_link' collision mesh '../meshes/nofoot.stl' not found"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("meshes/nofoot.stl)"), std::string::npos) << e;  // the path looked at
}

TEST(AnyRobotModel, UnreadableMeshIsAnError) {
  const fs::path bad =
      package_copy() / "meshes" / "bad.stl";
  std::ofstream(bad) << "not a mesh";
  const std::string urdf = in_collision(kUrdf, "l_foot_link", "../meshes/foot.stl",
                                        "../meshes/" + bad.filename().string());
  const std::string e = load_error(urdf, kYaml);
  fs::remove(bad);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<link name=\"l_foot_link\">"))), std::string::npos)
      << e;
  EXPECT_NE(e.find("give an STL or DAE file assimp reads"), std::string::npos) << e;
}

TEST(AnyRobotModel, ContinuousJointWithoutConfigLimitsNamesTheConfigLine) {
  const std::string from =
      "{name: neck_yaw_joint, model: MX-28-2.0, servos: [{id: 17, direction: 1, zero_offset_deg: "
      "0.0}], limits_deg: [-120.0, 120.0]}";
  const std::string yaml = replace_once(kYaml, from,
                                        "{name: neck_yaw_joint, model: MX-28-2.0, servos: [{id: "
                                        "17, direction: 1, zero_offset_deg: 0.0}]}");
  const std::string e = load_error(kUrdf, yaml);
  EXPECT_NE(e.find(colon_line(line_of(yaml, "{name: neck_yaw_joint"))), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'neck_yaw_joint' is continuous"), std::string::npos) << e;
  EXPECT_NE(e.find("limits_deg: [lower, upper]"), std::string::npos) << e;
}

TEST(AnyRobotModel, ConfigLimitsMustLieWithinUrdfLimits) {
  const std::string yaml =
      replace_once(kYaml,
                   "{name: l_knee_joint, model: MX-64-2.0, servos: [{id: 4, direction: 1, "
                   "zero_offset_deg: 0.0}]}",
                   "{name: l_knee_joint, model: MX-64-2.0, servos: [{id: 4, direction: 1, "
                   "zero_offset_deg: 0.0}], limits_deg: [-10.0, 90.0]}");
  const std::string e = load_error(kUrdf, yaml);
  EXPECT_NE(e.find(colon_line(line_of(yaml, "{name: l_knee_joint"))), std::string::npos) << e;
  EXPECT_NE(e.find("'l_knee_joint' limits_deg lie outside its URDF <limit>"), std::string::npos)
      << e;
}

TEST(AnyRobotModel, AFootWithoutCollisionIsALoadError) {
  // Drop the left foot's <collision> (keep the visual).
  std::string urdf = kUrdf;
  const auto link = urdf.find("<link name=\"l_foot_link\">");
  const auto start = urdf.find("<collision>", link);
  const auto end = urdf.find("</collision>", start) + std::string("</collision>").size();
  urdf.erase(start, end - start);
  const std::string e = load_error(urdf, kYaml);
  EXPECT_NE(e.find(colon_line(line_of(urdf, "<link name=\"l_foot_link\">"))), std::string::npos)
      << e;
  EXPECT_NE(e.find("foot link 'l_foot_link' (of sole 'l_sole') has no <collision>"),
            std::string::npos)
      << e;
}

TEST(AnyRobotModel, StandingPoseOutsideTheLimitsNamesItsLine) {
  const std::string yaml = replace_once(kYaml, "l_knee_joint: 40.0", "l_knee_joint: 170.0");
  const std::string e = load_error(kUrdf, yaml);
  EXPECT_NE(e.find(colon_line(line_of(yaml, "l_knee_joint: 170.0"))), std::string::npos) << e;
  EXPECT_NE(e.find("standing_pose_deg.l_knee_joint lies outside the joint limits"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("[0, 131.78"), std::string::npos) << e;
}

}  // namespace
}  // namespace capstep::control
