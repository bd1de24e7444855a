// Bad input in the configuration files every tool reads: the robot YAML (loadRobot: pronk-model,
// the controller, the emulator, pronk-dbc alike) and world files (the emulator). Each case is an
// edit of a bundled file that used to be accepted; now each is one error naming the file and
// the key.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "core/common/error.hpp"
#include "core/model/robot_config.hpp"
#include "sim/emulator.hpp"
#include "sim/world_config.hpp"
#include "test/support/random_robot.hpp"

namespace pronk {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A bundled file with one edit, written to a temporary file; `load` reads it and must throw an
// InputError whose message holds the file's path and every fragment.
template <class Load>
void expectRefused(const std::string& original, const std::string& from, const std::string& to,
                   std::initializer_list<std::string> fragments, Load&& load) {
  SCOPED_TRACE(from + " -> " + to);
  const auto pos = original.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  std::string text = original;
  text.replace(pos, from.size(), to);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("pronk_bad_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  try {
    load(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    for (const std::string& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

std::string robotYaml() {
  return std::regex_replace(slurp(test::robotConfigPath("a30")), std::regex("urdf: a30.urdf"),
                            "urdf: " + test::sourceDir() + "/config/robots/a30.urdf");
}

TEST(BadConfig, RobotValuesOutOfRangeAreRefused) {
  const std::string y = robotYaml();
  auto load = [](const std::string& p) { model::loadRobot(p); };
  expectRefused(y, "LF_KFE: {bus: 0, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}",
                "LF_KFE: {bus: 0, id: 3, model: pronk-d40, direction: 1, zero_offset: 20}",
                {"motors.LF_KFE.zero_offset", "outside pronk-d40's"}, load);
  expectRefused(y, "base_height: 0.484", "base_height: 1e308", {"nominal_stance.base_height"}, load);
  expectRefused(y, "name: pronk-a30", "name: pronk-a30\nname: twice", {"key 'name' appears twice"}, load);
  expectRefused(y, "imu: {bus: 4}", "imu: {bus: 0}", {"imu.bus", "carries the motor of LF_HAA"}, load);
}

TEST(BadConfig, WorldValuesOutOfRangeAreRefused) {
  const std::string w = slurp(test::sourceDir() + "/config/worlds/flat.yaml") + "\n";
  auto load = [](const std::string& p) { sim::loadWorldConfig(p); };
  expectRefused(w, "description:", "drivers: {latency: 1e308}\ndescription:", {"drivers.latency"}, load);
  expectRefused(w, "description:", "disturbances: [{start: 1, duration: 0.2, force: [1e308, 0, 0]}]\ndescription:",
                {"disturbances[0].force"}, load);
  expectRefused(w, "description:", "faults: {unplugged_buses: [99]}\ndescription:", {"faults.unplugged_buses"}, load);
  expectRefused(w, "description:", "physics: {dt: 0.0005}\nphysics: {dt: 0.001}\ndescription:",
                {"key 'physics' appears twice"}, load);
}

// Joint and bus names in a world's faults are checked against the robot when the emulator starts:
// a typo used to turn a fault test into a no-op.
TEST(BadConfig, WorldFaultsNamingNoJointOrBusOfTheRobotAreRefused) {
  const model::Robot robot = model::loadRobot(test::robotConfigPath("a30"));
  const std::string w = slurp(test::sourceDir() + "/config/worlds/flat.yaml") + "\n";
  auto start = [&](const std::string& p) {
    sim::EmulatorOptions o;
    o.bus = "udp:239.74.163.9:25300";
    o.lcm_url = "";
    sim::Emulator e(robot, sim::loadWorldConfig(p), o);
  };
  expectRefused(w, "description:", "faults: {silent_joints: [XX_KFE]}\ndescription:",
                {"faults.silent_joints", "'XX_KFE' is not a joint"}, start);
  expectRefused(w, "description:", "faults: {rest_joints: [LF_KNEE]}\ndescription:", {"faults.rest_joints"}, start);
  expectRefused(
      w, "description:", "faults: {unplugged_buses: [9]}\ndescription:", {"faults.unplugged_buses", "no bus 9"}, start);
  expectRefused(w, "description:", "setup: {joints: {LF_KNEE: {reversed: true}}}\ndescription:",
                {"setup.joints", "'LF_KNEE' is not a joint"}, start);
  expectRefused(w, "description:", "setup: {swapped_ids: [[LF_HAA, RF_HAAX]]}\ndescription:",
                {"setup.swapped_ids", "'RF_HAAX' is not a joint"}, start);
  // A swap is two drivers of one bus: the a30's LF_HAA is on bus 0, its RF_HAA on bus 1.
  expectRefused(w, "description:", "setup: {swapped_ids: [[LF_HAA, RF_HAA]]}\ndescription:",
                {"setup.swapped_ids", "different buses"}, start);
}

}  // namespace
}  // namespace pronk
