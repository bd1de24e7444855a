// Builds a Model from a URDF: the root link is the floating base; revolute, continuous and
// prismatic joints become bodies; links behind fixed joints are merged into their parent body
// (their mass added, their frame kept). Every failure is one pronk::InputError naming the source.
//
// Mass properties, as published URDFs have them (Model::load_report lists what was done):
//  - a link lighter than kNegligibleMassFraction of the robot's mass (a dummy root of 1 µg, a
//    frame-only link) is massless: its mass and inertia are left out;
//  - an inertia that is not physical (a negative principal moment, or moments that break the
//    triangle inequality, as rounded or placeholder sensor inertias do) is replaced by the nearest
//    physical one (the principal moments projected, the axes kept) when that changes the moments
//    by at most kInertiaRepairFraction, or whatever the change on a link lighter than
//    kLightLinkFraction of the robot (a camera, a cover: its inertia hardly enters the robot's);
//    a heavier link further from physical is a fault;
//  - every faulty link is named in the one error, not only the first.
inline constexpr double kNegligibleMassFraction = 1e-4;  // of the robot's total mass
inline constexpr double kInertiaRepairFraction = 0.05;   // of the principal moments' norm
inline constexpr double kLightLinkFraction = 0.01;       // of the robot's total mass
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
