#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/common/error.hpp"
#include "core/planning/gait.hpp"
#include "core/planning/support_polygon.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::planning {
namespace {

enum { LF, RF, LH, RH };

const GaitLibrary& library() {
  static const GaitLibrary lib = loadGaits(test::sourceDir() + "/config/gaits.yaml");
  return lib;
}
const Gait& gait(const char* name) {
  const Gait* g = library().find(name);
  if (g == nullptr) throw std::runtime_error(std::string("no gait ") + name);
  return *g;
}
int stanceCount(const ContactState& c) {
  return static_cast<int>(std::count(c.begin(), c.end(), true));
}

TEST(Gaits, AllSevenAndStandAreData) {
  for (const char* g : {"stand", "static_walk", "walking_trot", "trot", "flying_trot", "pace", "bound", "pronk"}) {
    EXPECT_NE(library().find(g), nullptr) << g;
  }
}

TEST(Gaits, EachHasItsCharacter) {
  const Gait& trot = gait("trot");
  EXPECT_EQ(trot.contacts(0.25), (ContactState{false, true, true, false}));  // LF+RH swing
  EXPECT_EQ(trot.contacts(0.75), (ContactState{true, false, false, true}));
  EXPECT_EQ(gait("pace").contacts(0.25), (ContactState{false, true, false, true}));  // left pair swings
  EXPECT_EQ(gait("bound").contacts(0.2), (ContactState{false, false, true, true}));  // front pair swings
  for (double p = 0.0; p < 1.0; p += 0.001) EXPECT_GE(stanceCount(gait("static_walk").contacts(p)), 3) << p;
  EXPECT_EQ(stanceCount(gait("flying_trot").contacts(0.65)), 0) << "flying trot has flight";
  EXPECT_EQ(stanceCount(gait("flying_trot").contacts(0.05)), 2) << "and starts on two legs, not in the air";
  EXPECT_EQ(stanceCount(gait("pronk").contacts(0.2)), 0);
  EXPECT_EQ(stanceCount(gait("walking_trot").contacts(0.45)), 4) << "walking trot has full stance";
  EXPECT_EQ(stanceCount(gait("stand").contacts(0.3)), 4);
  // Full-stance phases: walking trot 2 × 0.15 of 0.8 s (longest 0.12 s), trot none, stand all.
  EXPECT_NEAR(gait("walking_trot").fullStance(), 0.15 * 0.8, 1e-12);
  EXPECT_NEAR(gait("trot").fullStance(), 0.0, 1e-12);
  EXPECT_NEAR(gait("stand").fullStance(), 1.0, 1e-12);
  EXPECT_NEAR(gait("static_walk").fullStance(), 0.05 * gait("static_walk").cycle, 1e-12);
}

void expectWellFormed(const std::vector<ContactPhase>& s, double horizon, double min_duration) {
  ASSERT_FALSE(s.empty());
  EXPECT_DOUBLE_EQ(s.front().start, 0.0);
  EXPECT_NEAR(s.back().end, horizon, 1e-12);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0) {
      EXPECT_DOUBLE_EQ(s[i].start, s[i - 1].end);
      EXPECT_NE(s[i].stance, s[i - 1].stance);
    }
    if (i > 0 && i + 1 < s.size()) {
      EXPECT_GE(s[i].end - s[i].start, min_duration - 1e-12) << i;
    }
  }
}

TEST(ContactSchedule, FollowsTheGaitAndMergesShortPhases) {
  for (const char* name : {"static_walk", "walking_trot", "trot", "flying_trot", "pace", "bound", "pronk"}) {
    SCOPED_TRACE(name);
    const Gait& g = gait(name);
    const auto s = contactSchedule(g, 0.3, 2.0 * g.cycle);
    expectWellFormed(s, 2.0 * g.cycle, 0.05);
    // Away from merged slivers, the schedule is the gait's contacts.
    for (const ContactPhase& p : s) {
      if (p.end - p.start < 0.06) continue;
      const double mid = 0.5 * (p.start + p.end);
      EXPECT_EQ(p.stance, g.contacts(0.3 + mid / g.cycle)) << mid;
    }
  }
  // A trot's two swing phases per cycle, each half the cycle.
  const double cycle = gait("trot").cycle;
  const auto trot = contactSchedule(gait("trot"), 0.0, cycle);
  ASSERT_EQ(trot.size(), 2u);
  EXPECT_NEAR(trot[0].end, cycle / 2, 1e-12);
}

// A trot whose pairs overlap by 0.07 of a 0.6 s cycle: 42 ms of four-foot stance, shorter than
// 50 ms, so each sliver is merged into a neighbour and only two-foot phases remain inside.
TEST(ContactSchedule, SliversShorterThanTheMinimumAreMerged) {
  Gait g;
  g.name = "overlapping_trot";
  g.cycle = 0.6;
  g.swings = {true, true, true, true};
  g.lift_off = {0.0, 0.5, 0.5, 0.0};
  g.touch_down = {0.43, 0.93, 0.93, 0.43};
  const auto s = contactSchedule(g, 0.1, 1.8);
  expectWellFormed(s, 1.8, 0.05);
  for (std::size_t i = 1; i + 1 < s.size(); ++i) EXPECT_EQ(stanceCount(s[i].stance), 2) << i;
  // With a 30 ms minimum the slivers stay.
  const auto kept = contactSchedule(g, 0.1, 1.8, nullptr, 0.03);
  EXPECT_TRUE(std::any_of(kept.begin(), kept.end(), [](const ContactPhase& p) { return stanceCount(p.stance) == 4; }));
}

TEST(ContactSchedule, TransitionsAtTheCycleEndThroughFullStance) {
  const Gait& trot = gait("trot");
  const Gait& walk = gait("static_walk");
  const double phase = 0.6;
  const auto s = contactSchedule(trot, phase, 3.0, &walk);
  expectWellFormed(s, 3.0, 0.05);
  const double t_end = (1.0 - phase) * trot.cycle;
  const double pause = std::max({trot.fullStance(), walk.fullStance(), library().full_stance_min});
  // Until the cycle ends: the trot. Then all four feet down for the pause, then the walk from 0.
  bool found = false;
  for (const ContactPhase& p : s) {
    if (std::abs(p.start - t_end) < 1e-9) {
      found = true;
      EXPECT_EQ(stanceCount(p.stance), 4);
      EXPECT_GE(p.end - p.start, pause - 1e-9);
    }
    if (p.end <= t_end + 1e-9 && p.end - p.start > 0.06) {
      EXPECT_EQ(p.stance, trot.contacts(phase + 0.5 * (p.start + p.end) / trot.cycle));
    }
    if (p.start >= t_end + pause - 1e-9 && p.end - p.start > 0.06) {
      EXPECT_EQ(p.stance, walk.contacts((0.5 * (p.start + p.end) - t_end - pause) / walk.cycle));
    }
  }
  EXPECT_TRUE(found) << "no full stance at the end of the trot's cycle";
}

TEST(Gaits, BadFilesAreNamed) {
  const std::string path = (std::filesystem::temp_directory_path() / "pronk_gaits_test.yaml").string();
  auto expect = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(path) << text;
    try {
      loadGaits(path);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  // Gaits name roles, not a robot's leg names.
  expect("gaits: {trot: {cycle: 0.5, legs: {LF: [0, 0.5]}}}\n", "'LF' is not a leg role (front_left, front_right");
  expect("gaits: {trot: {cycle: 0.5, legs: {front_left: [0, 1.5]}}}\n", "gaits.trot.legs.front_left");
  expect("gaits: {trot: {cycle: 0.5, legs: {front_left: [0.2, 0.2]}}}\n", "same phase");
  expect("gaits: {trot: {cycle: 0, legs: {}}}\n", "gaits.trot.cycle");
  expect("gaits: {trot: {cycle: 0.5, legs: {}, duty: 3}}\n", "unknown key 'duty'");
  expect("gaits: {bound: {cycle: 0.5, legs: {}, stance_length: 0.1}}\n", "gaits.bound.stance_length");
  expect("gaits: {bound: {cycle: 0.5, legs: {}, foothold_phase: 1.5}}\n", "gaits.bound.foothold_phase");
  expect("gaits: {bound: {cycle: 0.5, legs: {}, swing_height: 0.1}}\n", "gaits.bound.swing_height");
  std::filesystem::remove(path);
}

// The library's full_stance_min is the shortest pause of a gait change, wherever a pause is made
// (it was read and then ignored: every caller used 0.15).
TEST(Gaits, TheLibrarysFullStanceMinIsThePause) {
  const std::string path = (std::filesystem::temp_directory_path() / "pronk_gaits_pause.yaml").string();
  std::ofstream(path) << "gaits: {stand: {cycle: 1.0, legs: {}}, trot: {cycle: 0.5, legs: {front_left: [0, 0.5], "
                         "hind_right: [0, 0.5], front_right: [0.5, 0], hind_left: [0.5, 0]}}}\nfull_stance_min: 0.4\n";
  const GaitLibrary lib = loadGaits(path);
  std::filesystem::remove(path);
  const Gait& trot = *lib.find("trot");
  const Gait& stand = *lib.find("stand");
  EXPECT_DOUBLE_EQ(transitionPause(trot, stand), std::max(0.4, stand.fullStance()));
  EXPECT_DOUBLE_EQ(transitionPause(trot, trot), 0.4);
  // The schedule of a change holds every foot down that long after the trot's cycle.
  const auto s = contactSchedule(trot, 0.0, 2.0, &trot);
  ASSERT_GE(s.size(), 3u);
  double longest = 0.0;
  for (const ContactPhase& p : s)
    if (p.stance == ContactState{true, true, true, true}) longest = std::max(longest, p.end - p.start);
  EXPECT_NEAR(longest, 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(gait("trot").full_stance_min, library().full_stance_min);
}

// Footholds under the hips a quarter of the stance after touch-down for every gait but the bound,
// whose pairs land inward of the hips at touch-down, and swing lower.
TEST(Gaits, OnlyTheBoundStepsInward) {
  for (const Gait& g : library().gaits) {
    if (g.name == "bound") {
      EXPECT_GT(g.stance_length, 0.5);
      EXPECT_LT(g.stance_length, 1.0);
      EXPECT_EQ(g.foothold_phase, 0.0);
      EXPECT_EQ(g.swing_height, 0.8);
    } else {
      EXPECT_EQ(g.stance_length, 1.0) << g.name;
      EXPECT_EQ(g.foothold_phase, 0.25) << g.name;
      EXPECT_EQ(g.swing_height, 1.0) << g.name;
    }
  }
}

// A robot's gait_cycles replace the library's cycles and nothing else.
TEST(Gaits, RobotCyclesReplaceTheLibrarys) {
  const std::string path = test::sourceDir() + "/config/gaits.yaml";
  for (const char* name : {"a30", "m9"}) {
    SCOPED_TRACE(name);
    const model::RobotConfig robot = model::loadRobot(test::robotConfigPath(name)).config;
    const GaitLibrary lib = loadGaits(path, robot);
    ASSERT_EQ(lib.gaits.size(), library().gaits.size());
    for (std::size_t k = 0; k < lib.gaits.size(); ++k) {
      const Gait &g = lib.gaits[k], &file = library().gaits[k];
      const auto it = std::find_if(robot.gait_cycles.begin(), robot.gait_cycles.end(),
                                   [&](const auto& c) { return c.first == g.name; });
      EXPECT_EQ(g.cycle, it == robot.gait_cycles.end() ? file.cycle : it->second) << g.name;
      EXPECT_EQ(g.swings, file.swings);
      EXPECT_EQ(g.lift_off, file.lift_off);
      EXPECT_EQ(g.touch_down, file.touch_down);
    }
  }
  // The m9 runs its flying trot faster than the library's 0.5 s (config/robots/m9.yaml).
  const model::RobotConfig m9 = model::loadRobot(test::robotConfigPath("m9")).config;
  EXPECT_LT(loadGaits(path, m9).find("flying_trot")->cycle, library().find("flying_trot")->cycle);

  model::RobotConfig bad = m9;
  bad.gait_cycles = {{"gallop", 0.3}};
  try {
    loadGaits(path, bad);
    ADD_FAILURE() << "an unknown gait was accepted";
  } catch (const InputError& e) {
    for (const std::string& frag : {bad.config_path, std::string("gait_cycles.gallop"), path})
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

TEST(SupportPolygon, HullOfFourFeetContainsTheirCentroid) {
  const std::vector<Eigen::Vector2d> feet{{0.35, 0.25}, {0.35, -0.25}, {-0.3, 0.25}, {-0.3, -0.25}};
  const SupportPolygon p = supportPolygon(feet);
  ASSERT_EQ(p.vertices.size(), 4u);
  EXPECT_NEAR(p.margin({0.025, 0.0}), 0.25, 1e-12);  // the nearest edges are y = ±0.25
  EXPECT_FALSE(p.contains({0.4, 0.0}));
  for (const auto& f : feet) EXPECT_NEAR(p.margin(f), 0.0, 1e-12);
}

TEST(SupportPolygon, LinesAndPointsAreInflated) {
  const std::vector<Eigen::Vector2d> diagonal{{0.35, 0.25}, {-0.3, -0.25}};
  const SupportPolygon line = supportPolygon(diagonal);
  ASSERT_EQ(line.vertices.size(), 4u);
  EXPECT_NEAR(line.margin({0.025, 0.0}), 0.0005, 1e-12);  // half of 1 mm
  const Eigen::Vector2d off = Eigen::Vector2d(0.025, 0.0) + 0.001 * Eigen::Vector2d(-0.5, 0.65).normalized();
  EXPECT_FALSE(line.contains(off));
  const SupportPolygon point = supportPolygon(std::vector<Eigen::Vector2d>{{0.1, 0.2}});
  EXPECT_NEAR(point.margin({0.1, 0.2}), 0.005, 1e-12);  // half of 1 cm
  EXPECT_TRUE(supportPolygon({}).edges.empty());
  // Three feet on one line are a line too.
  const SupportPolygon collinear = supportPolygon(std::vector<Eigen::Vector2d>{{0, 0}, {1, 0}, {0.5, 0}});
  EXPECT_NEAR(collinear.margin({0.5, 0.0}), 0.0005, 1e-12);
}

TEST(SupportPolygon, RandomPointsAllInsideTheirHull) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    std::vector<Eigen::Vector2d> pts(3 + k % 3);
    for (auto& p : pts) p = {u(rng), u(rng)};
    const SupportPolygon poly = supportPolygon(pts);
    for (const auto& p : pts) EXPECT_GE(poly.margin(p), -1e-12);
    for (const auto& v : poly.vertices) {
      EXPECT_TRUE(std::any_of(pts.begin(), pts.end(), [&](const auto& p) { return (p - v).norm() < 1e-12; }));
    }
    for (const PolygonEdge& e : poly.edges) EXPECT_NEAR(e.d.norm(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace pronk::planning
