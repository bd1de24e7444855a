#include "core/model/mesh_bounds.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace pronk::model {
namespace {

namespace fs = std::filesystem;

// Every vertex of the node's meshes and its children's, in the scene's root frame.
void grow(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, MeshBox& box, bool& any) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      const Eigen::Vector3d e(p.x, p.y, p.z);
      box.lo = any ? box.lo.cwiseMin(e) : e;
      box.hi = any ? box.hi.cwiseMax(e) : e;
      any = true;
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) grow(scene, *node.mChildren[c], X, box, any);
}

}  // namespace

std::string resolveMeshPath(const std::string& filename, const std::string& urdf_path) {
  const fs::path base = fs::path(urdf_path).parent_path();
  const std::string package = "package://";
  const std::string file = "file://";
  if (filename.rfind(package, 0) == 0) {
    const std::string rest = filename.substr(package.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return "";
    const std::string name = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    std::error_code ec;
    for (fs::path dir = fs::absolute(base, ec); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == name && fs::is_regular_file(dir / inside)) return (dir / inside).string();
      if (fs::is_regular_file(dir / name / inside)) return (dir / name / inside).string();
      if (dir == dir.parent_path()) break;
    }
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream paths(env);
      for (std::string p; std::getline(paths, p, ':');)
        if (!p.empty() && fs::is_regular_file(fs::path(p) / name / inside))
          return (fs::path(p) / name / inside).string();
    }
    return "";
  }
  const fs::path p = filename.rfind(file, 0) == 0 ? fs::path(filename.substr(file.size())) : fs::path(filename);
  const fs::path full = p.is_absolute() ? p : base / p;
  return fs::is_regular_file(full) ? full.string() : "";
}

std::optional<MeshBox> meshBounds(const std::string& path, std::string& why) {
  Assimp::Importer importer;
  // COLLADA files carry their own up axis and unit; assimp applies both to the root node, and the
  // box is taken in the root's frame, as ROS's mesh loaders read these files.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    why = importer.GetErrorString();
    if (why.empty()) why = "unreadable";
    return std::nullopt;
  }
  MeshBox box{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool any = false;
  grow(*scene, *scene->mRootNode, aiMatrix4x4(), box, any);
  if (!any || !box.lo.allFinite() || !box.hi.allFinite()) {
    why = "no vertices";
    return std::nullopt;
  }
  return box;
}

}  // namespace pronk::model
