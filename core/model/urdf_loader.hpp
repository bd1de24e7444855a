// Builds a Model from a URDF: the root link is the floating base; revolute, continuous and
// prismatic joints become bodies; links behind fixed joints are merged into their parent body
// (their mass added, their frame kept). Every failure is one pronk::InputError naming the source.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/model/model.hpp"

namespace pronk::model {

// joint_order: names of all movable joints in the order wanted for q_j; empty = tree order.
Model loadUrdfFile(const std::string& path, const std::vector<std::string>& joint_order = {});
Model loadUrdfString(const std::string& xml, std::string_view source_name,
                     const std::vector<std::string>& joint_order = {});

}  // namespace pronk::model
