// The ODE world against the model it was built from, and against physics.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>

#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"
#include "sim/ode_world.hpp"
#include "test/support/random_robot.hpp"
#include "test/support/robot_variants.hpp"

namespace pronk::sim {
namespace {

struct Fixture {
  model::Robot robot;
  std::vector<int> feet;
  explicit Fixture(const char* name) : robot(model::loadRobot(test::robotConfigPath(name))) {
    for (const auto& leg : robot.config.legs) feet.push_back(leg.foot_collision);
  }
};

// q and u survive the trip into ODE's bodies and joints and back.
TEST(OdeWorld, StateRoundTrip) {
  Fixture f("a30");
  OdeWorld world(f.robot.model, flatWorld(), f.feet);
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q = test::randomConfiguration(f.robot.model, rng);
    for (int j = 0; j < 12; ++j)
      q[7 + j] = std::uniform_real_distribution<double>(-0.6, 0.6)(rng) + (j % 3 == 2 ? -1.0 : 0.0);
    const Eigen::VectorXd u = test::randomVelocity(f.robot.model, rng);
    world.setState(q, u);
    Eigen::VectorXd q2, u2;
    world.getState(q2, u2);
    EXPECT_LT((q2.head<3>() - q.head<3>()).norm(), 1e-12);
    EXPECT_LT(std::min((q2.segment<4>(3) - q.segment<4>(3)).norm(), (q2.segment<4>(3) + q.segment<4>(3)).norm()),
              1e-12);
    EXPECT_LT((q2.tail(12) - q.tail(12)).norm(), 1e-9);
    EXPECT_LT((u2 - u).norm(), 1e-9);
  }
}

// ODE's accelerations of the free-floating robot (no contacts) equal M⁻¹(Sᵀτ − h).
TEST(OdeWorld, ForwardDynamicsAgreesWithTheModel) {
  for (const char* name : {"a30", "m9"}) {
    Fixture f(name);
    const model::Model& m = f.robot.model;
    OdeWorld world(m, flatWorld(), f.feet);
    world.enableContacts(false);
    model::Data data(m);
    std::mt19937 rng(2);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd q = test::randomConfiguration(m, rng);
      for (int j = 0; j < 12; ++j)
        q[7 + j] = std::uniform_real_distribution<double>(-0.5, 0.5)(rng) + (j % 3 == 2 ? -1.2 : 0.3);
      q[2] = 5.0;
      const Eigen::VectorXd u = test::randomVelocity(m, rng) * 0.5;
      Eigen::VectorXd tau(12);
      for (int j = 0; j < 12; ++j) tau[j] = std::uniform_real_distribution<double>(-5, 5)(rng);
      model::computeAll(m, data, q, u);
      Eigen::VectorXd generalized = Eigen::VectorXd::Zero(m.nu);
      generalized.tail(12) = tau;
      const Eigen::VectorXd u_dot = data.M.llt().solve(generalized - data.h);

      // ODE steps at the velocity level: one step enforces J v₊ = 0 without J̇v, which then arrives
      // through the constraint-error correction (ERP) within a few steps. So the acceleration is
      // read once that correction is steady: over steps 50..60 of 1 µs, where q, u have not moved.
      const double dt = 1e-6;
      world.setState(q, u);
      world.setJointTorques(tau);
      Eigen::VectorXd q1, u1, u2;
      for (int s = 0; s < 50; ++s) world.step(dt);
      world.getState(q1, u1);
      for (int s = 0; s < 10; ++s) world.step(dt);
      world.getState(q1, u2);
      const Eigen::VectorXd fd = (u2 - u1) / (10 * dt);
      EXPECT_LT((fd - u_dot).norm(), 3e-4 * (1.0 + u_dot.norm()))
          << name << " state " << k << "\node " << fd.transpose() << "\nmodel " << u_dot.transpose();
    }
  }
}

// Dropped from 10 cm above its stance with the joints held by a stiff PD, the robot lands, comes
// to rest, and the ground carries its weight through the feet, sunk by about weight / (4 k).
TEST(OdeWorld, DropTestComesToRestOnItsFeet) {
  for (const char* name : {"a30", "m9"}) {
    Fixture f(name);
    const model::Model& m = f.robot.model;
    const WorldConfig w = flatWorld();
    OdeWorld world(m, w, f.feet);
    Eigen::VectorXd q = f.robot.nominalConfiguration();
    q[2] += 0.1;
    world.setState(q, Eigen::VectorXd::Zero(m.nu));
    const Eigen::VectorXd q_hold = f.robot.config.nominal_joints;
    const double kp = m.total_mass * 10.0, kd = m.total_mass * 0.3;
    Eigen::VectorXd qs, us;
    double deepest = 0.0;
    for (int k = 0; k < 6000; ++k) {  // 3 s
      world.getState(qs, us);
      world.setJointTorques(kp * (q_hold - qs.tail(12)) - kd * us.tail(12));
      world.step();
      ASSERT_TRUE(qs.allFinite() && us.allFinite()) << name << " step " << k;
      if (k > 4000) deepest = std::max(deepest, world.maxPenetration());
    }
    world.getState(qs, us);
    EXPECT_LT(us.norm(), 1e-2) << name << " still moving";
    EXPECT_NEAR(qs[2], f.robot.config.nominal_base_height, 0.03) << name;
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const FootContact& c : world.feet()) {
      EXPECT_TRUE(c.in_contact) << name;
      total += c.force_W;
    }
    const double weight = m.total_mass * 9.81;
    EXPECT_NEAR(total.z(), weight, 0.01 * weight) << name;
    EXPECT_LT(total.head<2>().norm(), 0.01 * weight) << name;
    EXPECT_LT(deepest, 2.0 * weight / (4 * w.contact.stiffness) + 1e-4) << name;
    EXPECT_GT(deepest, 0.5 * weight / (4 * w.contact.stiffness)) << name;
  }
}

// Free flight without gravity or torques: energy is conserved up to the integrator's error.
TEST(OdeWorld, TorqueFreeFlightConservesEnergy) {
  Fixture f("m9");
  WorldConfig w = flatWorld();
  w.gravity.setZero();
  OdeWorld world(f.robot.model, w, f.feet);
  world.enableContacts(false);
  std::mt19937 rng(3);
  Eigen::VectorXd q = f.robot.nominalConfiguration();
  q[2] = 3.0;
  world.setState(q, test::randomVelocity(f.robot.model, rng) * 0.5);
  const double e0 = world.kineticEnergy();
  for (int k = 0; k < 2000; ++k) world.step();
  EXPECT_NEAR(world.kineticEnergy(), e0, 0.002 * e0);
}

// The emulator collides a mesh as the loader's bounding box: the a30 with its base box given as an
// STL mesh, dropped on its back, comes to rest as the a30 does; with the mesh missing (left out,
// and said so) the base sinks to where its legs' shapes hold it, 3.5 cm lower.
TEST(OdeWorld, AMeshCollidesAsItsBoundingBox) {
  auto rest_height = [](const model::Robot& robot) {
    std::vector<int> feet;
    for (const auto& leg : robot.config.legs) feet.push_back(leg.foot_collision);
    OdeWorld world(robot.model, flatWorld(), feet);
    Eigen::VectorXd q = robot.nominalConfiguration();
    q[2] = 0.4;
    q.segment<4>(3) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).coeffs();
    world.setState(q, Eigen::VectorXd::Zero(robot.model.nu));
    world.setJointTorques(Eigen::VectorXd::Zero(robot.model.nj));
    for (int k = 0; k < 1500; ++k) world.step();
    Eigen::VectorXd qs, us;
    world.getState(qs, us);
    return qs[2];
  };
  const double a30 = rest_height(model::loadRobot(test::robotConfigPath("a30")));
  test::A30Variant v;
  v.mesh_base = test::A30Variant::MeshBase::kYes;
  const std::string mesh = test::writeA30Variant(v, "ode_mesh");
  const double with_mesh = rest_height(model::loadRobot(mesh));
  v.mesh_base = test::A30Variant::MeshBase::kMissing;
  const std::string missing = test::writeA30Variant(v, "ode_missing");
  const double without = rest_height(model::loadRobot(missing));
  std::filesystem::remove_all(std::filesystem::path(mesh).parent_path());
  std::filesystem::remove_all(std::filesystem::path(missing).parent_path());
  EXPECT_NEAR(a30, 0.09, 0.01) << "on its back: the base box's half height";
  EXPECT_NEAR(with_mesh, a30, 0.002);
  EXPECT_LT(without, a30 - 0.02);
}

// The same inputs give the same trajectory, bit for bit.
TEST(OdeWorld, Deterministic) {
  Fixture f("a30");
  auto run = [&] {
    OdeWorld world(f.robot.model, flatWorld(), f.feet);
    Eigen::VectorXd q = f.robot.nominalConfiguration();
    q[2] += 0.05;
    world.setState(q, Eigen::VectorXd::Zero(f.robot.model.nu));
    Eigen::VectorXd qs, us;
    for (int k = 0; k < 1000; ++k) {
      world.getState(qs, us);
      world.setJointTorques(300.0 * (f.robot.config.nominal_joints - qs.tail(12)) - 5.0 * us.tail(12));
      world.step();
    }
    world.getState(qs, us);
    Eigen::VectorXd s(qs.size() + us.size());
    s << qs, us;
    return s;
  };
  const Eigen::VectorXd a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0);
}

}  // namespace
}  // namespace pronk::sim
