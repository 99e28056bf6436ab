#pragma once
/// Mesh collision geometry of a URDF (`<mesh filename=... scale=...>`), for the model's collision
/// shapes. Configure-time only (file I/O, allocation, exceptions).
///
/// A mesh becomes one box: the bounding box of its vertices in the mesh's own frame (after the
/// URDF scale and the file's node transforms), centred where the vertices are. COLLADA files are
/// read as rviz and MoveIt read them: the file's <unit> applies, its <up_axis> does not (assimp's
/// root rotation to y-up is dropped; ROS meshes are z-up in the link frame). ODE collides boxes
/// with the ground and with each other robustly and with few contacts (4 per foot on the floor);
/// feet, the only shapes that touch the ground in normal use, are box-like plates. Why not convex
/// hulls: docs/simulation.md, "Mesh collision geometry".
///
/// Paths are resolved as ROS tools do (resource_retriever): `package://NAME/rest` looks for a
/// folder NAME in each search folder (the config's `mesh_search_path`, then every entry of
/// ROS_PACKAGE_PATH), as NAME itself or one level down (ROS workspaces hold packages in
/// sub-folders); `file:///abs` and absolute paths are taken as they are; any other path is
/// relative to the URDF file's folder.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace capstep::control::detail {

/// Where a mesh URI points; the list of places looked at (for the error message) in `tried`.
/// Empty string if not found.
std::string resolve_mesh_path(const std::string& uri, const std::string& urdf_path,
                              const std::vector<std::string>& search_dirs,
                              std::vector<std::string>& tried);

/// Axis-aligned bounds of a mesh file's vertices, in metres, in the mesh frame.
struct MeshBounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::size_t vertices = 0;
};

/// Reads an STL, DAE (or any format assimp reads) and returns its vertex bounds with `scale`
/// applied. Throws std::runtime_error with assimp's message if it cannot be read or has no
/// vertices.
MeshBounds mesh_bounds(const std::string& path, const Eigen::Vector3d& scale);

}  // namespace capstep::control::detail
