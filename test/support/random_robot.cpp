#include "test/support/random_robot.hpp"

#include <Eigen/Geometry>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/model/robot_config.hpp"
#include "core/model/urdf_loader.hpp"

namespace pronk::test {

std::string sourceDir() {
  const char* dir = std::getenv("PRONK_SOURCE_DIR");
  return dir != nullptr ? dir : PRONK_SOURCE_DIR_DEFAULT;
}

std::string robotConfigPath(const std::string& name) {
  return sourceDir() + "/config/robots/" + name + ".yaml";
}

namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

std::string vec(double x, double y, double z) {
  std::ostringstream s;
  s.precision(17);
  s << x << ' ' << y << ' ' << z;
  return s.str();
}

std::string randomXyz(std::mt19937& rng, double r) {
  return vec(uniform(rng, -r, r), uniform(rng, -r, r), uniform(rng, -r, r));
}
std::string randomRpy(std::mt19937& rng) {
  return vec(uniform(rng, -3, 3), uniform(rng, -1.5, 1.5), uniform(rng, -3, 3));
}

// A physically valid inertia: principal moments from a random box, rotated at random.
std::string randomInertial(std::mt19937& rng) {
  const double m = uniform(rng, 0.2, 3.0);
  const double a = uniform(rng, 0.02, 0.4), b = uniform(rng, 0.02, 0.4), c = uniform(rng, 0.02, 0.4);
  const Eigen::Vector3d d(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
  const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  const Eigen::Matrix3d I = R * d.asDiagonal() * R.transpose();
  std::ostringstream s;
  s.precision(17);
  s << "<inertial><origin xyz=\"" << randomXyz(rng, 0.2) << "\" rpy=\"" << randomRpy(rng) << "\"/>"
    << "<mass value=\"" << m << "\"/><inertia ixx=\"" << I(0, 0) << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2)
    << "\" iyy=\"" << I(1, 1) << "\" iyz=\"" << I(1, 2) << "\" izz=\"" << I(2, 2) << "\"/></inertial>";
  return s.str();
}

}  // namespace

std::string randomTreeUrdf(std::mt19937& rng, int n_joints) {
  std::srand(static_cast<unsigned>(rng()));  // Eigen's UnitRandom draws from rand()
  std::ostringstream u;
  u << "<robot name=\"random_tree\"><link name=\"root\"/>"
    << "<link name=\"trunk\">" << randomInertial(rng) << "</link>"
    << "<joint name=\"root_fixed\" type=\"fixed\"><parent link=\"root\"/><child link=\"trunk\"/>"
    << "<origin xyz=\"" << randomXyz(rng, 0.1) << "\" rpy=\"" << randomRpy(rng) << "\"/></joint>";
  std::vector<std::string> links{"trunk"};
  int fixed = 0;
  for (int k = 0; k < n_joints; ++k) {
    const std::string parent = links[std::uniform_int_distribution<std::size_t>(0, links.size() - 1)(rng)];
    const std::string child = "link" + std::to_string(k);
    const char* type = k == 2 ? "prismatic" : (k % 4 == 3 ? "continuous" : "revolute");
    Eigen::Vector3d axis = Eigen::Vector3d::Random();
    if (k % 5 == 0) axis = Eigen::Vector3d::Unit(k % 3) * 2.5;  // unnormalized in the file
    u << "<link name=\"" << child << "\">" << randomInertial(rng) << "</link>"
      << "<joint name=\"j" << k << "\" type=\"" << type << "\"><parent link=\"" << parent << "\"/><child link=\""
      << child << "\"/><origin xyz=\"" << randomXyz(rng, 0.4) << "\" rpy=\"" << randomRpy(rng) << "\"/>"
      << "<axis xyz=\"" << vec(axis.x(), axis.y(), axis.z()) << "\"/>"
      << "<limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"20\"/></joint>";
    links.push_back(child);
    if (k % 3 == 1) {  // a massive link behind a fixed joint: merged into `child`
      const std::string f = "fixed" + std::to_string(fixed++);
      u << "<link name=\"" << f << "\">" << randomInertial(rng) << "</link>"
        << "<joint name=\"" << f << "_joint\" type=\"fixed\"><parent link=\"" << child << "\"/><child link=\"" << f
        << "\"/><origin xyz=\"" << randomXyz(rng, 0.3) << "\" rpy=\"" << randomRpy(rng) << "\"/></joint>";
      links.push_back(f);
    }
  }
  u << "</robot>";
  return u.str();
}

std::vector<NamedModel> propertyTestModels() {
  std::vector<NamedModel> out;
  out.push_back({"a30", model::loadRobot(robotConfigPath("a30")).model});
  out.push_back({"m9", model::loadRobot(robotConfigPath("m9")).model});
  for (unsigned seed : {7u, 11u}) {
    std::mt19937 rng(seed);
    out.push_back(
        {"random_tree_" + std::to_string(seed), model::loadUrdfString(randomTreeUrdf(rng, 12), "random tree")});
  }
  return out;
}

std::string propertyTestModelName(const ::testing::TestParamInfo<int>& info) {
  static const char* const names[] = {"a30", "m9", "random_tree_7", "random_tree_11"};
  return names[info.param];
}

Eigen::VectorXd randomConfiguration(const model::Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.nq);
  for (int i = 0; i < 3; ++i) q[i] = uniform(rng, -2.0, 2.0);
  Eigen::Vector4d quat;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 4; ++i) quat[i] = n(rng);
  q.segment<4>(3) = quat.normalized();
  for (int k = 0; k < model.nj; ++k) q[7 + k] = uniform(rng, -2.5, 2.5);
  return q;
}

Eigen::VectorXd randomVelocity(const model::Model& model, std::mt19937& rng) {
  Eigen::VectorXd u(model.nu);
  for (int i = 0; i < model.nu; ++i) u[i] = uniform(rng, -2.0, 2.0);
  return u;
}

}  // namespace pronk::test
