#include "control/model/mesh_shape.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace capstep::control::detail {
namespace {

namespace fs = std::filesystem;

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::vector<std::string> split_path_list(const char* env) {
  std::vector<std::string> out;
  if (env == nullptr) return out;
  std::string s(env);
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(':', start);
    const std::string part =
        s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!part.empty()) out.push_back(part);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

Eigen::Vector3d to_eigen(const aiVector3D& v) {
  return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)};
}

void extend_bounds(const aiNode* node, const aiScene* scene, const aiMatrix4x4& parent,
                   MeshBounds& b) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      const Eigen::Vector3d q = to_eigen(p);
      if (b.vertices == 0) {
        b.min = b.max = q;
      } else {
        b.min = b.min.cwiseMin(q);
        b.max = b.max.cwiseMax(q);
      }
      ++b.vertices;
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) extend_bounds(node->mChildren[c], scene, T, b);
}

bool is_collada(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".dae";
}

// A COLLADA file's <asset><unit meter="..."/>: metres per file unit (1 without one).
double collada_unit_m(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return 1.0;
  const tinyxml2::XMLElement* root = doc.RootElement();
  const tinyxml2::XMLElement* asset = root ? root->FirstChildElement("asset") : nullptr;
  const tinyxml2::XMLElement* unit = asset ? asset->FirstChildElement("unit") : nullptr;
  const double m = unit ? unit->DoubleAttribute("meter", 1.0) : 1.0;
  return m > 0.0 ? m : 1.0;
}

}  // namespace

std::string resolve_mesh_path(const std::string& uri, const std::string& urdf_path,
                              const std::vector<std::string>& search_dirs,
                              std::vector<std::string>& tried) {
  tried.clear();
  const std::string pkg = "package://";
  const std::string file = "file://";
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
    std::vector<std::string> dirs = search_dirs;
    for (const auto& d : split_path_list(std::getenv("ROS_PACKAGE_PATH"))) dirs.push_back(d);
    for (const auto& d : dirs) {
      const fs::path direct = fs::path(d) / name / inside;
      tried.push_back(direct.string());
      if (is_file(direct)) return direct.string();
      std::error_code ec;
      for (const auto& sub : fs::directory_iterator(d, ec)) {  // a workspace's src/<package>
        const fs::path nested = sub.path() / name / inside;
        if (is_file(nested)) return nested.string();
      }
    }
    return {};
  }
  fs::path p = uri.rfind(file, 0) == 0 ? fs::path(uri.substr(file.size())) : fs::path(uri);
  if (p.is_relative()) p = fs::path(urdf_path).parent_path() / p;
  tried.push_back(p.string());
  return is_file(p) ? p.string() : std::string();
}

MeshBounds mesh_bounds(const std::string& path, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw std::runtime_error(std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  MeshBounds b;
  Eigen::Vector3d s = scale;
  if (is_collada(path)) {
    // As rviz and MoveIt load COLLADA: without the root node's transform, which is assimp's
    // rotation from the file's <up_axis> to y-up (ROS meshes are z-up in the link frame whatever
    // the tag says) and its unit scale; the <unit> scale applied instead.
    const aiNode* root = scene->mRootNode;
    for (unsigned m = 0; m < root->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[root->mMeshes[m]];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const Eigen::Vector3d q = to_eigen(mesh->mVertices[v]);
        b.min = b.vertices == 0 ? q : Eigen::Vector3d(b.min.cwiseMin(q));
        b.max = b.vertices == 0 ? q : Eigen::Vector3d(b.max.cwiseMax(q));
        ++b.vertices;
      }
    }
    for (unsigned c = 0; c < root->mNumChildren; ++c) {
      extend_bounds(root->mChildren[c], scene, aiMatrix4x4(), b);
    }
    s *= collada_unit_m(path);
  } else {
    extend_bounds(scene->mRootNode, scene, aiMatrix4x4(), b);
  }
  if (b.vertices == 0) throw std::runtime_error("mesh has no vertices");
  const Eigen::Vector3d lo = b.min.cwiseProduct(s), hi = b.max.cwiseProduct(s);
  b.min = lo.cwiseMin(hi);
  b.max = lo.cwiseMax(hi);
  return b;
}

}  // namespace capstep::control::detail
