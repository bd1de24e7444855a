#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "sim/world_config.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::sim {
namespace {

TEST(WorldConfig, BundledWorldsLoad) {
  for (const char* w : {"flat", "slope10", "step_down", "rough", "faults_demo"}) {
    const WorldConfig c = loadWorldConfig(test::sourceDir() + "/config/worlds/" + w + ".yaml");
    EXPECT_FALSE(c.terrain.empty()) << w;
  }
  const WorldConfig slope = loadWorldConfig(test::sourceDir() + "/config/worlds/slope10.yaml");
  EXPECT_NEAR(slope.terrain[0].slope_rad, 10 * M_PI / 180, 1e-12);
  const WorldConfig rough = loadWorldConfig(test::sourceDir() + "/config/worlds/rough.yaml");
  EXPECT_EQ(rough.terrain.size(), 1u + 40u * 20u);
  const WorldConfig faults = loadWorldConfig(test::sourceDir() + "/config/worlds/faults_demo.yaml");
  EXPECT_DOUBLE_EQ(faults.faults.frame_loss, 0.05);
  EXPECT_EQ(faults.faults.silent_joints, std::vector<std::string>{"RH_KFE"});
  ASSERT_EQ(faults.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(faults.disturbances[0].force_W.y(), 100.0);
}

TEST(WorldConfig, EachFaultIsNamed) {
  const std::string path = (std::filesystem::temp_directory_path() / "pronk_world_test.yaml").string();
  auto expect = [&](const std::string& text, std::initializer_list<std::string> fragments) {
    std::ofstream(path) << text;
    try {
      loadWorldConfig(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
      for (const std::string& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  };
  expect("physics: {dt: 0.001}\n", {"missing key 'terrain'"});
  expect("terrain: []\n", {"terrain", "non-empty"});
  expect("terrain:\n  - {plane: {slope_deg: 60}}\n", {"terrain[0].plane.slope_deg", "must be in"});
  expect("terrain:\n  - {plane: {}, box: {center: [0,0,0], size: [1,1,1]}}\n", {"terrain[0]", "exactly one"});
  expect("terrain:\n  - {box: {center: [0,0,0], size: [1,-1,1]}}\n", {"terrain[0].box.size", "positive"});
  expect("terrain:\n  - {rough: {area: [0,0,100,100], cell: 0.05, height: 0.1}}\n", {"more than 20000 cells"});
  expect("terrain:\n  - {plane: {}}\nphysics: {dt: 0.01}\n", {"physics.dt", "must be in"});
  expect("terrain:\n  - {plane: {}}\nfaults: {frame_loss: 1.5}\n", {"faults.frame_loss"});
  expect("terrain:\n  - {plane: {}}\nfaults: {silent_joint: [X]}\n", {"unknown key 'silent_joint'"});
  expect("terrain:\n  - {plane: {}}\nstart: {pose: sitting}\n", {"start.pose", "standing or lying"});
  expect("terrain:\n  - {plane: {}}\ndisturbances:\n  - {start: 1, force: [0, 0]}\n", {"disturbances[0]"});
  expect("terrain: [\n", {"not valid YAML"});
  std::filesystem::remove(path);
  try {
    loadWorldConfig("/nonexistent/world.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open world file"), std::string::npos);
  }
}

}  // namespace
}  // namespace pronk::sim
