// The bounding box of a URDF's collision mesh, for the collision shape that stands for it: the
// model and the emulator collide primitives, and a mesh's box (in the mesh's own frame, so a
// shank's box follows the shank) keeps a body or a leg from passing through the ground. Meshes
// are read with assimp (STL, COLLADA, OBJ and the rest it reads).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace pronk::model {

struct MeshBox {
  Eigen::Vector3d lo;  // corners, in the mesh file's frame and units (before the URDF's scale)
  Eigen::Vector3d hi;
};

// The file a URDF mesh filename names: "package://NAME/rest" is looked for under every folder
// NAME above the URDF's folder, then under ROS_PACKAGE_PATH's entries; "file://path" and plain
// paths (relative to the URDF's folder) as they are. Empty if none exists.
std::string resolveMeshPath(const std::string& filename, const std::string& urdf_path);

// The box around every vertex of the mesh, or nothing with the reason in `why`.
std::optional<MeshBox> meshBounds(const std::string& path, std::string& why);

}  // namespace pronk::model
