// Test fixtures: the bundled robots, random kinematic trees, random states.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/model.hpp"

namespace pronk::test {

// Root of the source tree (ctest sets PRONK_SOURCE_DIR).
std::string sourceDir();
std::string robotConfigPath(const std::string& name);  // config/robots/<name>.yaml

// A URDF of a random tree: n_joints movable joints (revolute, continuous, one prismatic) on
// random parents, axes in random directions, link frames and inertial frames anywhere, some
// links hanging behind fixed joints.
std::string randomTreeUrdf(std::mt19937& rng, int n_joints);

// The models every property test runs on: both bundled robots and two random trees.
struct NamedModel {
  std::string name;
  model::Model model;
};
std::vector<NamedModel> propertyTestModels();
// Test-name generator for suites parameterized by an index into propertyTestModels().
std::string propertyTestModelName(const ::testing::TestParamInfo<int>& info);

Eigen::VectorXd randomConfiguration(const model::Model& model, std::mt19937& rng);
Eigen::VectorXd randomVelocity(const model::Model& model, std::mt19937& rng);

}  // namespace pronk::test
