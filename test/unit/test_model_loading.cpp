// Building models from URDF and robot configs: what is merged and ordered how, the bundled
// robots' physical figures, and every error path (one InputError naming the file and the fault).
#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <regex>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"
#include "core/model/urdf_loader.hpp"
#include "test/support/random_robot.hpp"
#include "test/support/robot_variants.hpp"

namespace pronk::model {
namespace {

// Runs f, expects an InputError whose message contains every fragment.
template <typename F>
void expectInputError(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no error raised";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << msg;
  }
}

const char* kLinkBase =
    "<link name=\"base\"><inertial><mass value=\"5\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
    "iyz=\"0\" izz=\"0.1\"/></inertial></link>";

std::string robotWith(const std::string& body) {
  return std::string("<robot name=\"r\">") + kLinkBase + body + "</robot>";
}

std::string inertial(const std::string& mass, const std::string& diag) {
  return "<inertial><mass value=\"" + mass + "\"/><inertia ixx=\"" + diag + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + diag +
         "\" iyz=\"0\" izz=\"" + diag + "\"/></inertial>";
}

std::string hinge(const std::string& name, const std::string& child, const std::string& axis = "0 1 0",
                  const std::string& type = "revolute") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"base\"/><child link=\"" + child +
         "\"/><axis xyz=\"" + axis + "\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"5\"/></joint>";
}

TEST(UrdfLoading, BundledRobotsHaveTheirPublishedSizes) {
  const Robot a30 = loadRobot(test::robotConfigPath("a30"));
  const Robot m9 = loadRobot(test::robotConfigPath("m9"));
  EXPECT_EQ(a30.model.nj, 12);
  EXPECT_EQ(m9.model.nj, 12);
  EXPECT_NEAR(a30.model.total_mass, 30.0, 1.0);
  EXPECT_NEAR(m9.model.total_mass, 9.0, 0.5);
  EXPECT_DOUBLE_EQ(a30.config.joint_limits[a30.model.jointIndex("LF_KFE")].effort, 40.0);
  EXPECT_DOUBLE_EQ(m9.config.joint_limits[m9.model.jointIndex("LF_HFE")].effort, 17.0);
  EXPECT_DOUBLE_EQ(m9.config.joint_limits[m9.model.jointIndex("LF_KFE")].effort, 26.0);
  EXPECT_EQ(a30.config.legs.size(), 4u);
  // Merged bodies: base + 3 per leg; the feet are frames on the shanks.
  EXPECT_EQ(a30.model.nbodies(), 13);
  EXPECT_EQ(a30.model.frames[a30.config.legs[0].foot_frame].body, a30.model.joint_body[2]);
  for (const Robot* r : {&a30, &m9}) {
    for (const Inertia& in : r->model.inertia) {
      const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(in.I_C).eigenvalues();
      EXPECT_GT(l.minCoeff(), 0.0);
      EXPECT_GE(l[0] + l[1], l[2]);
    }
    // Joint order = legs in order, hip to foot.
    EXPECT_EQ(r->model.joint_names[0], "LF_HAA");
    EXPECT_EQ(r->model.joint_names[5], "RF_KFE");
    EXPECT_EQ(r->config.motors[3].bus, 1);
  }
  EXPECT_DOUBLE_EQ(a30.config.foot_radius, 0.03);
  EXPECT_DOUBLE_EQ(m9.config.foot_radius, 0.02);
}

// A link split in two through a fixed joint is the same body as the link with the summed
// mass properties, computed here by hand (parallel axis theorem).
TEST(UrdfLoading, FixedJointsMergeMassProperties) {
  const std::string split = robotWith(
      "<link name=\"arm\"><inertial><origin xyz=\"0 0 -0.1\"/><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" "
      "ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>"
      "<link name=\"tip\"><inertial><mass value=\"3\"/><inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" "
      "iyz=\"0\" izz=\"0.02\"/></inertial></link>" +
      hinge("j", "arm") +
      "<joint name=\"tip_fixed\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tip\"/>"
      "<origin xyz=\"0 0 -0.5\" rpy=\"0 0.3 0\"/></joint>");
  const Model m = loadUrdfString(split, "split");
  ASSERT_EQ(m.nbodies(), 2);
  const Inertia& in = m.inertia[1];
  EXPECT_DOUBLE_EQ(in.mass, 4.0);
  EXPECT_NEAR(in.p_BC.z(), (1 * -0.1 + 3 * -0.5) / 4.0, 1e-14);
  // About the merged CoM at z = −0.4: arm 0.3 below... arm at −0.1 (d = 0.3), tip at −0.5 (d = 0.1).
  EXPECT_NEAR(in.I_C(0, 0), 0.01 + 1 * 0.09 + 0.02 + 3 * 0.01, 1e-14);
  EXPECT_NEAR(in.I_C(2, 2), 0.03, 1e-14);
  const int tip = m.frameIndex("tip");
  ASSERT_GE(tip, 0);
  EXPECT_EQ(m.frames[tip].body, 1);
  EXPECT_NEAR(m.frames[tip].p_BF.z(), -0.5, 1e-15);
}

// Reordering the joints permutes M and nothing else.
TEST(UrdfLoading, JointOrderPermutesCoordinates) {
  std::mt19937 rng(3);
  const std::string urdf = test::randomTreeUrdf(rng, 6);
  const Model tree = loadUrdfString(urdf, "tree");
  std::vector<std::string> reversed(tree.joint_names.rbegin(), tree.joint_names.rend());
  const Model rev = loadUrdfString(urdf, "tree", reversed);
  Data dt(tree), dr(rev);
  Eigen::VectorXd q = test::randomConfiguration(tree, rng);
  Eigen::VectorXd q_rev = q;
  q_rev.tail(6) = q.tail(6).reverse();
  crba(tree, dt, q);
  crba(rev, dr, q_rev);
  Eigen::PermutationMatrix<Eigen::Dynamic> P(12);
  for (int i = 0; i < 6; ++i) P.indices()[i] = i;
  for (int k = 0; k < 6; ++k) P.indices()[6 + k] = 6 + (5 - k);
  const Eigen::MatrixXd expected = P * dt.M * P.transpose();
  EXPECT_LT((dr.M - expected).norm(), 1e-12);
}

TEST(UrdfLoading, ErrorsNameTheSourceAndTheFault) {
  expectInputError([] { loadUrdfFile("/nonexistent/robot.urdf"); }, {"/nonexistent/robot.urdf", "cannot open"});
  expectInputError([] { loadUrdfString("<robot name=\"r\"><link name=\"a\">", "broken.urdf"); },
                   {"broken.urdf", "not a valid URDF"});
  expectInputError([] { loadUrdfString("not xml at all", "junk.urdf"); }, {"junk.urdf", "not a valid URDF"});
  expectInputError(
      [] {
        loadUrdfString(robotWith("<link name=\"a\">" + inertial("1", "0.01") + "</link>" + hinge("j", "a", "0 0 0")),
                       "zero_axis.urdf");
      },
      {"zero_axis.urdf", "joint 'j'", "zero or invalid axis"});
  expectInputError(
      [] {
        loadUrdfString(
            robotWith("<link name=\"a\">" + inertial("1", "0.01") + "</link>" +
                      "<joint name=\"free\" type=\"floating\"><parent link=\"base\"/><child link=\"a\"/></joint>"),
            "float.urdf");
      },
      {"float.urdf", "joint 'free'", "only the root may float"});
  expectInputError(
      [] {
        loadUrdfString(
            robotWith("<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" "
                      "iyy=\"0.01\" iyz=\"0\" izz=\"0.05\"/></inertial></link>" +
                      hinge("j", "a")),
            "triangle.urdf");
      },
      {"triangle.urdf", "link 'a'", "triangle inequality"});
  expectInputError(
      [] {
        loadUrdfString(robotWith("<link name=\"a\">" + inertial("-1", "0.01") + "</link>" + hinge("j", "a")),
                       "neg.urdf");
      },
      {"neg.urdf", "link 'a'", "mass"});
  expectInputError([] { loadUrdfString(robotWith("<link name=\"a\"/>" + hinge("j", "a")), "massless.urdf"); },
                   {"massless.urdf", "joint 'j'", "moves no mass"});
  expectInputError(
      [] {
        loadUrdfString(robotWith("<link name=\"a\">" + inertial("0", "0.01") + "</link>" + hinge("j", "a")),
                       "inertia_no_mass.urdf");
      },
      {"inertia_no_mass.urdf", "no mass"});
  const std::string two = robotWith("<link name=\"a\">" + inertial("1", "0.01") + "</link><link name=\"b\">" +
                                    inertial("1", "0.01") + "</link>" + hinge("ja", "a") + hinge("jb", "b", "1 0 0"));
  expectInputError(
      [&] {
        loadUrdfString(two, "order.urdf", {"ja", "nope"});
      },
      {"order.urdf", "'nope'", "not a movable joint"});
  expectInputError([&] { loadUrdfString(two, "order.urdf", {"ja"}); }, {"order.urdf", "leaves out", "jb"});
  expectInputError([&] { loadUrdfString(two, "order.urdf", {"ja", "ja"}); }, {"order.urdf", "twice"});
  EXPECT_NO_THROW(loadUrdfString(two, "order.urdf", {"jb", "ja"}));
}

std::string inertia(const std::string& mass, double ixx, double iyy, double izz, double ixy = 0) {
  std::ostringstream s;
  s << std::setprecision(17) << "<inertial><mass value=\"" << mass << "\"/><inertia ixx=\"" << ixx << "\" ixy=\"" << ixy
    << "\" ixz=\"0\" iyy=\"" << iyy << "\" iyz=\"0\" izz=\"" << izz << "\"/></inertial>";
  return s.str();
}

// Published URDFs as they are: a dummy root of 1 µg (treated as massless), a link whose inertia
// misses the triangle inequality by a rounding (repaired to the nearest physical one, which is
// checked against the closed form: the moments moved by a third of the excess along (1, 1, −1),
// the axes kept), each reported; the rest of the robot is unchanged.
TEST(UrdfLoading, PublishedQuirksAreRepairedAndReported) {
  const double a = 0.010, b = 0.012, c = 0.0222;  // c exceeds a + b by 0.0002 (0.7 %)
  const std::string fixed =
      "<joint name=\"root_to_base\" type=\"fixed\"><parent link=\"dummy\"/><child link=\"base\"/></joint>";
  const std::string urdf = "<robot name=\"r\"><link name=\"dummy\">" + inertia("1e-9", 1e-6, 1e-6, 1e-6) + "</link>" +
                           kLinkBase + fixed + "<link name=\"a\">" + inertia("1", a, b, c, 0.001) + "</link>" +
                           hinge("j", "a") + "</robot>";
  const Model m = loadUrdfString(urdf, "published.urdf");
  ASSERT_EQ(m.load_report.size(), 2u);
  EXPECT_NE(m.load_report[0].find("link 'dummy'"), std::string::npos) << m.load_report[0];
  EXPECT_NE(m.load_report[0].find("treated as massless"), std::string::npos) << m.load_report[0];
  EXPECT_NE(m.load_report[1].find("link 'a'"), std::string::npos) << m.load_report[1];
  EXPECT_NE(m.load_report[1].find("repaired to the nearest physical"), std::string::npos) << m.load_report[1];
  EXPECT_EQ(m.total_mass, 6.0) << "the dummy's microgram is left out";
  // The repaired inertia, independently: the published matrix's eigen-decomposition, its moments
  // projected onto the triangle's plane.
  Eigen::Matrix3d I;
  I << a, 0.001, 0, 0.001, b, 0, 0, 0, c;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Vector3d l = eig.eigenvalues();
  ASSERT_GT(l[2], l[0] + l[1]);
  l += (l[2] - l[0] - l[1]) / 3.0 * Eigen::Vector3d(1, 1, -1);
  const Eigen::Matrix3d want = eig.eigenvectors() * l.asDiagonal() * eig.eigenvectors().transpose();
  const int body = m.joint_body[0];
  EXPECT_LT((m.inertia[body].I_C - want).norm(), 1e-15);
  const Eigen::Vector3d r = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.inertia[body].I_C).eigenvalues();
  EXPECT_NEAR(r[0] + r[1], r[2], 1e-15) << "on the boundary: the nearest physical point";
  // A URDF that needs nothing reports nothing.
  EXPECT_TRUE(loadUrdfString(robotWith("<link name=\"a\">" + inertial("1", "0.01") + "</link>" + hinge("j", "a")), "ok")
                  .load_report.empty());
}

// A real fault is refused, naming every offending link in one error.
TEST(UrdfLoading, EveryFaultyLinkIsNamed) {
  const std::string urdf = robotWith(
      "<link name=\"far\">" + inertia("1", 0.01, 0.01, 0.05) + "</link>" + "<link name=\"negative\">" +
      inertia("1", 0.01, 0.01, 0.01, 0.02) + "</link>" + "<link name=\"flat\">" + inertia("1", 0.01, 0.01, 0.03) +
      "</link>" + "<link name=\"fine\">" + inertial("1", "0.01") + "</link>" + hinge("j1", "far") +
      hinge("j2", "negative", "1 0 0") + hinge("j3", "flat", "0 0 1") + hinge("j4", "fine"));
  expectInputError(
      [&] { loadUrdfString(urdf, "faults.urdf"); },
      {"faults.urdf", "3 links with mass properties no physical body has", "link 'far'", "triangle inequality, 33",
       "link 'negative'", "not positive semi-definite", "link 'flat'", "triangle inequality, 17"});
  try {
    loadUrdfString(urdf, "faults.urdf");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("'fine'"), std::string::npos) << "a good link is not named";
  }
}

// Published quadruped URDFs load as their makers ship them (example-robot-data), with what was
// changed reported: the model's mass is the file's (summed here from its <mass> elements, without
// urdfdom) less exactly the links reported as massless; the ANYmal C's camera and hatch inertias
// are repaired, named; every collision mesh (the Go2's, Solo's and HyQ's) is read and stands as
// its bounding box, none left out.
TEST(UrdfLoading, PublishedQuadrupedUrdfsLoadAsShipped) {
  struct Case {
    const char* path;
    int massless, repaired, meshes;
  };
  const Case cases[] = {{"anymal_b_simple_description/robots/anymal.urdf", 5, 0, 0},
                        {"anymal_c_simple_description/urdf/anymal.urdf", 12, 5, 0},
                        {"a1_description/urdf/a1.urdf", 1, 0, 0},
                        {"go1_description/urdf/go1.urdf", 10, 0, 0},
                        {"go2_description/urdf/go2.urdf", 0, 0, 19},
                        {"solo_description/robots/solo12.urdf", 0, 0, 17},
                        {"hyq_description/robots/hyq_no_sensors.urdf", 5, 0, 9}};
  for (const Case& c : cases) {
    const std::string path = std::string(PRONK_EXAMPLE_ROBOT_DATA) + "/robots/" + c.path;
    SCOPED_TRACE(path);
    Model m;
    ASSERT_NO_THROW(m = loadUrdfFile(path));
    EXPECT_EQ(m.nj, 12);
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::regex mass_re("<mass\\s+value\\s*=\\s*\"([^\"]+)\"");
    double file_mass = 0.0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), mass_re); it != std::sregex_iterator(); ++it)
      file_mass += std::stod((*it)[1]);
    double dropped = 0.0;
    int massless = 0, repaired = 0, meshes = 0;
    for (const std::string& line : m.load_report) {
      if (line.find("treated as massless") != std::string::npos) {
        ++massless;
        dropped += std::stod(line.substr(line.find("': ") + 3));
      }
      repaired += line.find("repaired to the nearest physical") != std::string::npos;
      if (line.find("mesh collision shapes stand as their bounding boxes") != std::string::npos)
        meshes = std::stoi(line);
      EXPECT_EQ(line.find("left out"), std::string::npos) << line;
    }
    EXPECT_EQ(massless, c.massless);
    EXPECT_EQ(repaired, c.repaired);
    EXPECT_EQ(meshes, c.meshes);
    EXPECT_EQ(
        std::count_if(m.collisions.begin(), m.collisions.end(), [](const Collision& k) { return !k.mesh.empty(); }),
        c.meshes);
    EXPECT_NEAR(m.total_mass, file_mass - dropped, 1e-9 * file_mass);
  }
}

// Robot config errors: each case edits one line of the bundled a30 config.
// The a30's own gains block, which an edit replaces (a second `gains:` is an error of its own).
constexpr const char* kA30Gains = "gains:\n  swing_height: 0.10";

class RobotConfigErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream in(test::robotConfigPath("a30"));
    original_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    original_ = std::regex_replace(original_, std::regex("urdf: a30.urdf"),
                                   "urdf: " + test::sourceDir() + "/config/robots/a30.urdf");
    path_ = (std::filesystem::temp_directory_path() / ("pronk_cfg_" + std::to_string(::getpid()) + ".yaml")).string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // Writes the config with `from` replaced by `to` (which must occur) and loads it.
  void loadEdited(const std::string& from, const std::string& to) {
    const auto pos = original_.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    std::string text = original_;
    text.replace(pos, from.size(), to);
    std::ofstream(path_) << text;
    loadRobot(path_);
  }
  void expectError(const std::string& from, const std::string& to, std::initializer_list<std::string> fragments) {
    SCOPED_TRACE(from + " -> " + to);
    std::vector<std::string> all(fragments);
    all.push_back(path_);
    try {
      loadEdited(from, to);
      ADD_FAILURE() << "no error raised";
    } catch (const InputError& e) {
      for (const std::string& frag : all) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
    }
  }

  std::string original_;
  std::string path_;
};

TEST_F(RobotConfigErrors, UneditedCopyLoads) {
  EXPECT_NO_THROW(loadEdited("name: pronk-a30", "name: copy"));
}

TEST_F(RobotConfigErrors, EachFaultIsNamed) {
  expectError("name: pronk-a30", "nmae: pronk-a30", {"unknown key 'nmae'"});
  expectError("name: pronk-a30", "", {"missing key 'name'"});
  expectError("foot: LF_FOOT", "foot: LF_TOE", {"legs.LF", "'LF_TOE' is not a link"});
  expectError("foot: LF_FOOT", "foot: RF_FOOT", {"legs.LF", "does not move foot"});
  expectError("joints: [LF_HAA, LF_HFE, LF_KFE]", "joints: [LF_HAA, LF_HFE, LF_KNEE]",
              {"'LF_KNEE'", "not a movable joint"});
  expectError("joints: [LF_HAA, LF_HFE, LF_KFE]", "joints: [LF_HAA, LF_HFE]", {"leaves out", "LF_KFE"});
  expectError("LF_HAA: {position: [-0.7, 0.7]", "LF_HAA: {position: [-0.7, 0.9]",
              {"joint_limits.LF_HAA.position", "outside the URDF"});
  expectError("LF_HAA: {position: [-0.7, 0.7], velocity: 12.0", "LF_HAA: {position: [-0.7, 0.7], velocity: 13.0",
              {"joint_limits.LF_HAA.velocity", "exceeds"});
  expectError("LF_HAA: {position: [-0.7, 0.7], velocity: 12.0", "LF_HAA: {position: [-0.7, 0.7], velocity: fast",
              {"joint_limits.LF_HAA.velocity", "as a number"});
  expectError("LF_HAA: {position: [-0.7, 0.7], velocity: 12.0", "LF_HAA: {position: [-0.7, 0.7], velocity: .nan",
              {"joint_limits.LF_HAA.velocity", "finite"});
  expectError("  LF_HAA: {position", "  LF_HAX: {position", {"joint_limits", "'LF_HAX' is not a joint"});
  expectError("LF: [0.0, 0.6, -1.2]", "LF: [0.0, 0.6]", {"nominal_stance.joint_positions.LF", "3 joint angles"});
  expectError("LF: [0.0, 0.6, -1.2]", "LF: [0.0, 0.6, 1.2]",
              {"nominal_stance.joint_positions.LF", "outside its joint limits"});
  expectError("base_height: 0.484", "base_height: -0.1", {"nominal_stance.base_height", "must be in"});
  expectError("base_height: 0.484", "base_height: 0.5",
              {"nominal_stance: LF's sole is 1.61 cm above the ground at base_height 0.5 m", "disagree"});
  expectError("RH: [0.0, 0.6, -1.2]", "RH: [0.0, 0.3, -0.6]", {"nominal_stance: RH's sole is", "below the ground"});
  expectError("LF_HFE: {bus: 0, id: 2", "LF_HFE: {bus: 0, id: 1", {"motors.LF_HFE", "used by another joint"});
  expectError("LF_HFE: {bus: 0, id: 2", "LF_HFE: {bus: 0, id: 200", {"motors.LF_HFE.id", "1..127"});
  expectError("LF_HFE: {bus: 0, id: 2, model: pronk-d40, direction: 1",
              "LF_HFE: {bus: 0, id: 2, model: pronk-d40, direction: 2", {"motors.LF_HFE.direction"});
  expectError("LF_HFE: {bus: 0, id: 2, model: pronk-d40,", "LF_HFE: {bus: 0, id: 2, model: pronk-d40, gear: 2,",
              {"motors.LF_HFE", "unknown key 'gear'"});
  expectError("LF_HFE: {bus: 0, id: 2, model: pronk-d40", "LF_HFE: {bus: 0, id: 2, model: ak99",
              {"motors.LF_HFE.model", "unknown actuator model 'ak99'", "ak80-9"});
  // One protocol per bus; an ODrive's node id fits CANSimple's six bits.
  expectError("LF_HFE: {bus: 0, id: 2, model: pronk-d40", "LF_HFE: {bus: 0, id: 2, model: odrive-d6374-10",
              {"motors.LF_HFE.model", "bus 0 carries MIT mode (LF_HAA)", "ODrive CANSimple", "one protocol per bus"});
  expectError("LF_HAA: {bus: 0, id: 1, model: pronk-d40", "LF_HAA: {bus: 0, id: 63, model: odrive-d6374-10",
              {"motors.LF_HAA.id", "1..62"});
  expectError("imu: {bus: 4}", "imu: {bus: 99}", {"imu.bus", "0..15"});
  expectError("imu: {bus: 4}", "imu: {bus: 4, rate: 5}", {"imu", "unknown key 'rate'"});
  expectError("imu: {bus: 4}", "imu: {bus: 4}\ngait_cycles: {trot: 0.01}", {"gait_cycles.trot", "0.1"});
  expectError("imu: {bus: 4}", "imu: {bus: 4}\ngait_cycles: [trot, 0.3]", {"gait_cycles", "must map"});
  expectError(kA30Gains, "gains: {swing_hight: 0.1}", {"gains", "unknown key 'swing_hight'"});
  expectError(kA30Gains, "gains: {swing_height: 2}", {"gains.swing_height", "must be in"});
  expectError(kA30Gains, "gains: {base_kp: [100, -1, 150]}", {"gains.base_kp", "each must be in"});
  expectError(kA30Gains, "gains: {base_kd: [1, 2]}", {"gains.base_kd"});
  expectError("legs:", "legs: [\nxlegs:", {"not valid YAML"});
  // Roles: each leg has one, each role one leg, and a role is where its name says.
  expectError("{name: LF, role: front_left, ", "{name: LF, ", {"legs[0]", "missing key 'role'"});
  expectError("role: front_left", "role: front", {"legs[0].role", "'front' is not a leg role", "hind_right"});
  expectError("role: front_right", "role: front_left", {"legs[1].role", "front_left is also leg LF's role"});
  expectError(
      "{name: LF, role: front_left, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}\n"
      "  - {name: RF, role: front_right,",
      "{name: LF, role: front_right, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}\n"
      "  - {name: RF, role: front_left,",
      {"legs: RF is front_left and LF front_right, but RF's hip is not left of LF's", "a role is wrong"});
  expectError(
      "{name: RF, role: front_right, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}\n"
      "  - {name: LH, role: hind_left,",
      "{name: RF, role: hind_left, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}\n"
      "  - {name: LH, role: front_right,",
      {"legs: LF is front_left and RF hind_left, but LF's hip is not ahead of RF's"});
  expectError("  - {name: RH, role: hind_right, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}\n", "",
              {"legs", "must list the robot's 4 legs"});
  expectError("foot: LF_FOOT}", "foot: LF_FOOT, contact: {radius: 0.03, centre: [0, 0]}}",
              {"legs.LF.contact.centre", "[x, y, z]"});
  expectError("foot: LF_FOOT}", "foot: LF_FOOT, contact: {radius: 0, centre: [0, 0, 0]}}",
              {"legs.LF.contact.radius", "must be in"});
  expectError("foot: LF_FOOT}", "foot: LF_FOOT, contact: {radius: 0.05, centre: [0, 0, 0]}}",
              {"legs.RF: contact sphere of radius 0.03 m, LF's 0.05 m", "one radius"});
  expectError("config/robots/a30.urdf", "config/robots/a31.urdf", {"urdf: no file", "a31.urdf"});
  // The calibration posture: inside the stops, and a tolerance that tells whole rotor turns
  // (the pronk-d40's 10:1 turn is 0.628 rad at the joint).
  expectError("LF: [0.0, 0.8, -1.6]", "LF: [0.0, 0.8, 0.5]",
              {"calibration.joint_positions.LF", "'LF_KFE' is outside its stops"});
  expectError("tolerance: 0.01", "tolerance: 0.32", {"calibration.tolerance", "not below half of LF_HAA's rotor turn"});
  expectError("tolerance: 0.01", "tolerance: 0.01\n  jig: true", {"calibration", "unknown key 'jig'"});
  expectError("  tolerance: 0.01", "", {"calibration", "missing key 'tolerance'"});
}

// Published URDFs put the foot frame where their makers like (ANYmal's at the sole, 2.3 cm
// below the sphere's centre), give the foot a mesh, and name the legs their own way. The same
// a30 written each of those ways is the same robot: the same joint order, foot centres,
// Jacobians and dynamics at any state, and a load report that says what was taken how.
TEST(RobotDescriptions, TheFootIsTheContactSpheresCentreAndLegsAreTheirRoles) {
  const Robot a30 = loadRobot(test::robotConfigPath("a30"));
  struct Case {
    test::A30Variant v;
    const char* tag;
    std::vector<std::string> report;  // fragments of the load report
  };
  const std::vector<Case> cases{
      {{true, false, false},
       "raised",
       {"legs.LF: the contact sphere's centre is 2.5 cm from LF_FOOT's origin",
        "the foot frame is LF_FOOT/contact_centre"}},
      {{false, true, false},
       "mesh",
       {"legs.RH.contact: contact sphere of radius 0.03 m at (0, 0, 0) in RH_FOOT, from the config"}},
      {{true, true, true},
       "all",
       {"legs.FL.contact: contact sphere of radius 0.03 m at (0, 0, -0.025) in LF_FOOT",
        "legs.HR: the contact sphere's centre is 2.5 cm"}},
  };
  std::mt19937 rng(7);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.tag);
    const std::string path = test::writeA30Variant(c.v, c.tag);
    const Robot r = loadRobot(path);
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
    std::string report;
    for (const std::string& line : r.model.load_report) report += line + "\n";
    for (const std::string& frag : c.report) EXPECT_NE(report.find(frag), std::string::npos) << report;
    ASSERT_EQ(r.model.joint_names, a30.model.joint_names);
    EXPECT_EQ(r.config.foot_radius, a30.config.foot_radius);
    EXPECT_NEAR(r.model.total_mass, a30.model.total_mass, 1e-12);
    EXPECT_EQ((r.nominalConfiguration() - a30.nominalConfiguration()).norm(), 0.0);
    for (int k = 0; k < kLegs; ++k) {
      EXPECT_EQ(r.config.legs[k].role, a30.config.legs[k].role);
      EXPECT_EQ(r.config.legs[k].name,
                c.v.maker_leg_names ? std::string("FL FR HL HR").substr(3 * k, 2) : a30.config.legs[k].name);
      EXPECT_EQ(r.config.legs[k].joints, a30.config.legs[k].joints);
    }
    Data d(r.model), d0(a30.model);
    Eigen::MatrixXd J(3, r.model.nu), J0(3, a30.model.nu);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(r.model, rng);
      const Eigen::VectorXd u = test::randomVelocity(r.model, rng);
      computeAll(r.model, d, q, u);
      computeAll(a30.model, d0, q, u);
      for (int k = 0; k < kLegs; ++k) {
        const int f = r.config.legs[k].foot_frame, f0 = a30.config.legs[k].foot_frame;
        EXPECT_LT((d.p_WF[f] - d0.p_WF[f0]).norm(), 1e-12) << k;
        frameTranslationJacobian(r.model, d, f, J);
        frameTranslationJacobian(a30.model, d0, f0, J0);
        EXPECT_LT((J - J0).norm(), 1e-12) << k;
        EXPECT_LT((frameDrift(r.model, d, f) - frameDrift(a30.model, d0, f0)).norm(), 1e-10) << k;
      }
      EXPECT_LT((d.M - d0.M).norm(), 1e-12);
      EXPECT_LT((d.h - d0.h).norm(), 1e-10);
    }
  }
}

// A collision mesh stands as its bounding box in its own frame: the a30's base box written as an
// STL of half the size, off-centre in the file, scaled 2 and turned 90° by the URDF, is the same
// solid (the box turned, its sides swapped); a mesh that is not there is left out, said so.
TEST(RobotDescriptions, ACollisionMeshIsItsBoundingBox) {
  const Robot a30 = loadRobot(test::robotConfigPath("a30"));
  test::A30Variant v;
  v.mesh_base = test::A30Variant::MeshBase::kYes;
  const std::string path = test::writeA30Variant(v, "mesh_base");
  const Robot r = loadRobot(path);
  const Collision& box = r.model.collisions.front();
  const Collision& original = a30.model.collisions.front();
  ASSERT_EQ(box.body, 0);
  ASSERT_EQ(original.body, 0);
  EXPECT_EQ(box.shape, Collision::Shape::kBox);
  EXPECT_EQ(box.mesh, std::filesystem::path(path).parent_path() / "base.stl");
  // assimp reads vertices in single precision.
  EXPECT_LT((box.size - Eigen::Vector3d(0.25, 0.55, 0.18)).norm(), 1e-6);
  EXPECT_LT((box.p_BG - original.p_BG).norm(), 1e-6);
  EXPECT_LT((box.R_BG - Eigen::Matrix3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))).norm(), 1e-12);
  EXPECT_EQ(r.model.load_report.front().rfind("1 mesh collision shapes stand as their bounding boxes", 0), 0u)
      << r.model.load_report.front();
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());

  v.mesh_base = test::A30Variant::MeshBase::kMissing;
  const std::string missing = test::writeA30Variant(v, "mesh_missing");
  const Robot m = loadRobot(missing);
  std::filesystem::remove_all(std::filesystem::path(missing).parent_path());
  EXPECT_EQ(m.model.collisions.size(), a30.model.collisions.size() - 1);
  EXPECT_EQ(m.model.skipped_mesh_collisions, 1);
  EXPECT_NE(
      m.model.load_report.front().find("1 mesh collision shapes left out, unreadable: base (base.stl: not found)"),
      std::string::npos)
      << m.model.load_report.front();
}

// A foot with no sphere is refused unless the config gives its contact sphere, and the message
// says how.
TEST(RobotDescriptions, AMeshFootNeedsItsContactSphereInTheConfig) {
  const std::string path = test::writeA30Variant({false, true, false}, "nocontact");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex(", contact: \\{radius: 0.03, centre: \\[0, 0, 0\\]\\}"), "");
  std::ofstream(path) << text;
  expectInputError([&] { loadRobot(path); },
                   {path, "legs.LF", "foot link 'LF_FOOT' has no sphere collision", "contact: {radius, centre}"});
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

// The a30's tuning scaled by leg length l and mass m: lengths ∝ l, stiffnesses ∝ g/l, damping
// ∝ √(g/l), times ∝ √(l/g), forces ∝ m g.
TEST(RobotGainsScaling, FollowsLengthAndMass) {
  const RobotGains a = RobotGains{};
  const RobotGains same = scaledGains(kReferenceLegLength, kReferenceMass);
  EXPECT_DOUBLE_EQ(same.swing_height, a.swing_height);
  EXPECT_EQ(same.base_kp, a.base_kp);
  const RobotGains h = scaledGains(kReferenceLegLength / 4, kReferenceMass / 2);
  EXPECT_DOUBLE_EQ(h.swing_height, a.swing_height / 4);
  EXPECT_DOUBLE_EQ(h.stand_up_time, a.stand_up_time / 2);
  EXPECT_DOUBLE_EQ(h.contact_force, a.contact_force / 2);
  EXPECT_DOUBLE_EQ(h.touch_down_speed, a.touch_down_speed / 2);  // a speed: length over time
  EXPECT_DOUBLE_EQ(h.touch_down_depth, a.touch_down_depth / 4);
  EXPECT_TRUE(h.base_kp.isApprox(4 * a.base_kp));
  EXPECT_TRUE(h.orientation_kd.isApprox(2 * a.orientation_kd));
  EXPECT_DOUBLE_EQ(h.swing_kp, 4 * a.swing_kp);
  EXPECT_DOUBLE_EQ(h.swing_kd, 2 * a.swing_kd);
  EXPECT_DOUBLE_EQ(h.friction, a.friction);
}

// A config without `gains:` gets the scaled ones (for the a30, its own tuning); keys given
// replace theirs one by one.
TEST(RobotGainsScaling, TheConfigsGainsOverTheScaledOnes) {
  const Robot a30 = loadRobot(test::robotConfigPath("a30"));
  EXPECT_EQ(a30.config.gains.swing_height, 0.10);  // its own: the one key its config gives
  EXPECT_TRUE(a30.config.gains.base_kp.isApprox(RobotGains{}.base_kp, 1e-12));
  const Robot m9 = loadRobot(test::robotConfigPath("m9"));
  EXPECT_EQ(m9.config.gains.swing_height, 0.08);
  EXPECT_EQ(m9.config.gains.contact_force, 30.0);
  // The a30 with one key given: that key, the scaled value of every other.
  const std::string path = test::writeA30Variant({}, "gains", "{swing_kd: 44.0, touch_down_depth: 0}");
  const Robot edited = loadRobot(path);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  EXPECT_EQ(edited.config.gains.swing_kd, 44.0);
  EXPECT_EQ(edited.config.gains.touch_down_depth, 0.0);
  EXPECT_NEAR(edited.config.gains.swing_kp, RobotGains{}.swing_kp, 1e-9);
  EXPECT_NEAR(edited.config.gains.swing_height, RobotGains{}.swing_height, 1e-12);
}

TEST(RobotConfigFiles, MissingFilesAreNamed) {
  expectInputError([] { loadRobot("/nonexistent/robot.yaml"); }, {"/nonexistent/robot.yaml", "cannot open"});
}

}  // namespace
}  // namespace pronk::model
