#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "sim/world_config.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::sim {
namespace {

TEST(WorldConfig, BundledWorldsLoad) {
  int worlds = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() + "/config/worlds")) {
    if (e.path().extension() != ".yaml") continue;
    const WorldConfig c = loadWorldConfig(e.path().string());
    EXPECT_FALSE(c.terrain.empty()) << e.path();
    ++worlds;
  }
  EXPECT_GE(worlds, 16);
  const WorldConfig slope = loadWorldConfig(test::sourceDir() + "/config/worlds/slope10.yaml");
  EXPECT_NEAR(slope.terrain[0].slope_rad, 10 * M_PI / 180, 1e-12);
  const WorldConfig rough = loadWorldConfig(test::sourceDir() + "/config/worlds/rough.yaml");
  EXPECT_EQ(rough.terrain.size(), 1u + 40u * 20u);
  const WorldConfig faults = loadWorldConfig(test::sourceDir() + "/config/worlds/faults_demo.yaml");
  EXPECT_DOUBLE_EQ(faults.faults.frame_loss, 0.05);
  EXPECT_EQ(faults.faults.silent_joints, std::vector<std::string>{"RH_KFE"});
  ASSERT_EQ(faults.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(faults.disturbances[0].force_W.y(), 100.0);
  EXPECT_TRUE(faults.setup.empty());
  const WorldConfig bad = loadWorldConfig(test::sourceDir() + "/config/worlds/badly_set_up.yaml");
  ASSERT_EQ(bad.setup.joints.size(), 7u);
  EXPECT_EQ(bad.setup.joints[0].joint, "LF_KFE");
  EXPECT_DOUBLE_EQ(bad.setup.joints[0].zero_error, 0.2);
  EXPECT_EQ(bad.setup.joints[1].turns, 1);
  EXPECT_TRUE(bad.setup.joints[2].reversed);
  EXPECT_TRUE(bad.setup.joints[3].missing);
  EXPECT_EQ(bad.setup.joints[4].actuator, "ak70-10");
  EXPECT_TRUE(bad.setup.joints[5].random_power_up);
  EXPECT_EQ(bad.setup.joints[6].id, 9);
  EXPECT_EQ(bad.setup.joints[0].id, 0);
  ASSERT_EQ(bad.setup.swapped_ids.size(), 1u);
  EXPECT_EQ(bad.setup.swapped_ids[0], std::make_pair(std::string("RH_HAA"), std::string("RH_KFE")));
  EXPECT_EQ(bad.setup.seed, 3u);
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
  expect("terrain:\n  - {plane: {}}\nstart: {pose: sitting}\n", {"start.pose", "standing, lying or calibration"});
  expect("terrain:\n  - {plane: {}}\ndisturbances:\n  - {start: 1, force: [0, 0]}\n", {"disturbances[0]"});
  const std::string plane = "terrain:\n  - {plane: {}}\n";
  expect(plane + "setup: {joints: {LF_KFE: {zero_eror: 0.2}}}\n", {"setup.joints.LF_KFE", "unknown key 'zero_eror'"});
  expect(plane + "setup: {joints: {LF_KFE: {zero_error: 20}}}\n", {"setup.joints.LF_KFE.zero_error", "must be in"});
  expect(plane + "setup: {joints: {LF_KFE: {turns: 1.5}}}\n", {"setup.joints.LF_KFE.turns", "integer"});
  expect(plane + "setup: {joints: {LF_KFE: {turns: 40}}}\n", {"setup.joints.LF_KFE.turns", "-20..20"});
  expect(plane + "setup: {joints: {LF_KFE: {actuator: ak99}}}\n",
         {"setup.joints.LF_KFE.actuator", "'ak99' is not an actuator model", "ak70-10"});
  expect(plane + "setup: {joints: {LF_KFE: {reversed: maybe}}}\n", {"setup.joints.LF_KFE.reversed", "true or false"});
  expect(plane + "setup: {joints: {LF_KFE: {id: 0}}}\n", {"setup.joints.LF_KFE.id", "1..127"});
  expect(plane + "setup: {joints: {LF_KFE: {id: 200}}}\n", {"setup.joints.LF_KFE.id", "1..127"});
  expect(plane + "setup: {joints: [LF_KFE]}\n", {"setup.joints", "must map joint names"});
  expect(plane + "setup: {swapped_ids: [[LF_KFE]]}\n", {"setup.swapped_ids", "[JOINT_A, JOINT_B]"});
  expect(plane + "setup: {swapped_ids: [[LF_KFE, LF_KFE]]}\n", {"setup.swapped_ids", "with itself"});
  expect(plane + "setup: {swapped_ids: [[LF_KFE, LF_HFE], [LF_HAA, LF_KFE]]}\n", {"a joint in two swaps"});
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
