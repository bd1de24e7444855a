// The whole re-plan on the bundled robot, swing trajectories, leg IK against the model's forward
// kinematics, and the planner thread's hand-off.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <chrono>
#include <random>
#include <thread>

#include "core/common/min_jerk.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/configuration.hpp"
#include "core/model/data.hpp"
#include "core/planning/plan_tracker.hpp"
#include "core/planning/planner_thread.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::planning {
namespace {

const model::Robot& robot() {
  static const model::Robot r = model::loadRobot(test::robotConfigPath("a30"));
  return r;
}
const GaitLibrary& library() {
  static const GaitLibrary lib = loadGaits(test::sourceDir() + "/config/gaits.yaml");
  return lib;
}
const Gait& gait(const char* name) {
  return *library().find(name);
}
// The hip at p_CN from the CoM after t on the exact arc of a CoM starting at p_com with velocity v
// (heading frame at yaw 0) and yaw rate w: the CoM's path integrated numerically.
Eigen::Vector2d hipOnArc(const Eigen::Vector2d& p_com, const Eigen::Vector2d& p_CN, const Eigen::Vector2d& v, double w,
                         double t) {
  Eigen::Vector2d com = p_com;
  const int n = 4000;
  for (int i = 0; i < n; ++i) com += Eigen::Rotation2Dd(w * (i + 0.5) * t / n) * v * (t / n);
  return com + Eigen::Rotation2Dd(w * t) * p_CN;
}

// --- swing ------------------------------------------------------------------------------------

TEST(Swing, StartsAndEndsAtRestLeavesAtOnceAndClearsTheHigherEnd) {
  SwingSpec s{Eigen::Vector3d(0.1, 0.2, 0.0), Eigen::Vector3d(0.3, 0.15, 0.05), 0.1, 0.4, 0.08};
  const FootState a = swingState(s, 0.1), b = swingState(s, 0.4), mid = swingState(s, 0.25);
  EXPECT_LT((a.p - s.from).norm(), 1e-12);
  EXPECT_LT((b.p - s.to).norm(), 1e-12);
  EXPECT_LT(a.v.norm() + b.v.norm(), 1e-12);
  EXPECT_NEAR(mid.p.z(), 0.05 + 0.08, 1e-12);
  // Near the ends the velocity goes to zero continuously (zero touch-down velocity), and the
  // foot lands with no horizontal acceleration left.
  EXPECT_LT(swingState(s, 0.4 - 1e-6).v.norm(), 1e-4);
  EXPECT_LT(swingState(s, 0.4 - 1e-9).a.head<2>().norm(), 1e-6);
  // It leaves at once: a fifth of the way into the swing the foot has covered more than an eighth
  // of the distance and risen by more than 40 % of the lift height (with minimum-jerk blends:
  // 6 % and a quarter).
  const FootState early = swingState(s, 0.1 + 0.2 * 0.3);
  const Eigen::Vector2d d = (s.to - s.from).head<2>();
  EXPECT_GT((early.p - s.from).head<2>().dot(d) / d.squaredNorm(), 0.125);
  EXPECT_GT(early.p.z() - (s.from.z() + minJerk(0.2).q * (s.to.z() - s.from.z())), 0.4 * 0.08);
  // Derivatives against central differences.
  const double h = 1e-6;
  for (double t : {0.12, 0.2, 0.31, 0.39}) {
    const FootState f = swingState(s, t);
    EXPECT_LT((f.v - (swingState(s, t + h).p - swingState(s, t - h).p) / (2 * h)).norm(), 1e-6) << t;
    EXPECT_LT((f.a - (swingState(s, t + h).v - swingState(s, t - h).v) / (2 * h)).norm(), 1e-4) << t;
  }
  // The blend's own derivatives.
  for (double x : {0.1, 0.35, 0.8}) {
    EXPECT_NEAR(swingBlend(x).dq, (swingBlend(x + h).q - swingBlend(x - h).q) / (2 * h), 1e-8);
    EXPECT_NEAR(swingBlend(x).ddq, (swingBlend(x + h).dq - swingBlend(x - h).dq) / (2 * h), 1e-6);
  }
}

// --- IK ---------------------------------------------------------------------------------------

TEST(LegIk, RecoversReachableFeetWithinTheJointLimits) {
  LegIk ik(robot());
  std::mt19937 rng(5);
  const auto& cfg = robot().config;
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int leg = trial % 4;
    Eigen::Vector3d q_true;
    for (int k = 0; k < 3; ++k) {
      const model::JointLimits& lim = cfg.joint_limits[cfg.legs[leg].joints[k]];
      q_true[k] = std::uniform_real_distribution<double>(lim.q_min + 0.05, lim.q_max - 0.05)(rng);
    }
    const Eigen::Vector3d target = ik.footPosition(leg, q_true);
    // From a guess 0.3 rad off: local convergence is what the planner relies on (knot to knot).
    Eigen::Vector3d q = q_true + Eigen::Vector3d(0.3, -0.3, 0.3);
    const double err = ik.solve(leg, target, q);
    for (int k = 0; k < 3; ++k) {
      const model::JointLimits& lim = cfg.joint_limits[cfg.legs[leg].joints[k]];
      EXPECT_GE(q[k], lim.q_min - 1e-12);
      EXPECT_LE(q[k], lim.q_max + 1e-12);
    }
    // The reported error is the model's own FK error.
    EXPECT_NEAR(err, (ik.footPosition(leg, q) - target).norm(), 1e-12);
    if (err < 1e-6) ++solved;
  }
  EXPECT_GE(solved, 36);
}

// The former IK, kept as the reference: bounded nonlinear least squares on Ceres, the foot from
// the whole tree's forward kinematics.
class WholeTreeCeresIk {
 public:
  explicit WholeTreeCeresIk(const model::Robot& r)
      : robot_(r), data_(r.model), q_(r.nominalConfiguration()), J_(3, r.model.nu) {
    q_.head<3>().setZero();
    options_.linear_solver_type = ceres::DENSE_QR;
    options_.max_num_iterations = 100;
    options_.function_tolerance = 1e-16;
    options_.gradient_tolerance = 1e-16;
    options_.parameter_tolerance = 1e-14;
    options_.logging_type = ceres::SILENT;
  }
  Eigen::Vector3d foot(const model::Leg& l, const double* x, double* jac) {
    for (int k = 0; k < 3; ++k) q_[7 + l.joints[k]] = x[k];
    model::forwardKinematics(robot_.model, data_, q_);
    if (jac != nullptr) {
      model::frameTranslationJacobian(robot_.model, data_, l.foot_frame, J_);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) jac[3 * r + k] = J_(r, 6 + l.joints[k]);
    }
    return data_.p_WF[l.foot_frame];
  }
  double solve(int leg, const Eigen::Vector3d& target, Eigen::Vector3d& q) {
    const model::Leg& l = robot_.config.legs[leg];
    struct Residual final : ceres::SizedCostFunction<3, 3> {
      WholeTreeCeresIk* ik;
      const model::Leg* l;
      Eigen::Vector3d target;
      bool Evaluate(double const* const* p, double* r, double** j) const override {
        Eigen::Map<Eigen::Vector3d> residual(r);
        residual = ik->foot(*l, p[0], j != nullptr ? j[0] : nullptr) - target;
        return true;
      }
    };
    auto* res = new Residual;
    res->ik = this;
    res->l = &l;
    res->target = target;
    ceres::Problem problem;
    problem.AddResidualBlock(res, nullptr, q.data());
    for (int k = 0; k < 3; ++k) {
      const model::JointLimits& lim = robot_.config.joint_limits[l.joints[k]];
      q[k] = std::clamp(q[k], lim.q_min, lim.q_max);
      problem.SetParameterLowerBound(q.data(), k, lim.q_min);
      problem.SetParameterUpperBound(q.data(), k, lim.q_max);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options_, &problem, &summary);
    return (foot(l, q.data(), nullptr) - target).norm();
  }

 private:
  const model::Robot& robot_;
  model::Data data_;
  Eigen::VectorXd q_;
  Eigen::MatrixXd J_;
  ceres::Solver::Options options_;
};

// Against the former solutions, both robots: the same joint angles from the same guess for
// reachable feet (the planner's case: the previous knot is the guess), and every foot position
// equal to the whole tree's. Out of reach, the former solver often stopped short; there the
// solution must be a constrained minimum (the first-order conditions, with the gradient from
// central differences of the whole tree's foot), and no worse than the former one but rarely.
TEST(LegIk, MatchesTheWholeTreeSolutions) {
  for (const char* name : {"a30", "m9"}) {
    const model::Robot r = model::loadRobot(test::robotConfigPath(name));
    LegIk ik(r);
    WholeTreeCeresIk reference(r);
    std::mt19937 rng(7);
    int reachable = 0, worse = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const int leg = trial % 4;
      const model::Leg& l = r.config.legs[leg];
      Eigen::Vector3d q_true;
      for (int k = 0; k < 3; ++k) {
        const model::JointLimits& lim = r.config.joint_limits[l.joints[k]];
        q_true[k] = std::uniform_real_distribution<double>(lim.q_min, lim.q_max)(rng);
      }
      Eigen::Vector3d target = ik.footPosition(leg, q_true);
      EXPECT_LT((target - reference.foot(l, q_true.data(), nullptr)).norm(), 1e-12);
      const bool out_of_reach = trial % 3 == 0;
      if (out_of_reach) target += 0.5 * Eigen::Vector3d::Random();
      const Eigen::Vector3d guess = q_true + 0.2 * Eigen::Vector3d::Random();
      Eigen::Vector3d q = guess, q_ref = guess;
      const double err = ik.solve(leg, target, q);
      const double err_ref = reference.solve(leg, target, q_ref);
      EXPECT_NEAR(err, (reference.foot(l, q.data(), nullptr) - target).norm(), 1e-12);
      if (!out_of_reach) {
        ++reachable;
        EXPECT_LT(err, 1e-9) << name << " trial " << trial;
        EXPECT_LT((q - q_ref).norm(), 1e-6) << name << " trial " << trial;
        continue;
      }
      if (err > err_ref + 1e-9) ++worse;
      if (err < 1e-9) continue;
      for (int k = 0; k < 3; ++k) {
        // ∂(½‖p − target‖²)/∂q_k, and which way the bounds let q_k move.
        const double h = 1e-6;
        Eigen::Vector3d qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        const double grad = (0.5 * (reference.foot(l, qp.data(), nullptr) - target).squaredNorm() -
                             0.5 * (reference.foot(l, qm.data(), nullptr) - target).squaredNorm()) /
                            (2 * h);
        const model::JointLimits& lim = r.config.joint_limits[l.joints[k]];
        const double tol = 1e-7;
        if (q[k] <= lim.q_min) {
          EXPECT_GT(grad, -tol) << name << " trial " << trial << " joint " << k;
        } else if (q[k] >= lim.q_max) {
          EXPECT_LT(grad, tol) << name << " trial " << trial << " joint " << k;
        } else {
          EXPECT_LT(std::abs(grad), tol) << name << " trial " << trial << " joint " << k;
        }
      }
    }
    EXPECT_EQ(reachable, 133);
    EXPECT_LE(worse, 4) << name << ": worse than the former solution, of 67 out of reach";
  }
}

TEST(LegIk, SolveAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  LegIk ik(robot());
  Eigen::Vector3d q = robot().config.nominal_joints.segment<3>(3);
  const Eigen::Vector3d target = ik.footPosition(1, q) + Eigen::Vector3d(0.03, -0.02, 0.05);
  test::AllocationScope scope;
  for (int k = 0; k < 10; ++k) ik.solve(1, target + Eigen::Vector3d(0.0, 0.0, 0.01 * k), q);
  ik.solve(1, Eigen::Vector3d(5.0, 0.0, 0.0), q);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(LegIk, AnUnreachableFootGivesTheNearestPointNotNonsense) {
  LegIk ik(robot());
  Eigen::Vector3d q = robot().config.nominal_joints.segment<3>(0);
  const Eigen::Vector3d far(3.0, 2.0, -3.0);
  const double err = ik.solve(0, far, q);
  EXPECT_TRUE(q.allFinite());
  EXPECT_GT(err, 2.0);
  EXPECT_LT(err, (ik.footPosition(0, robot().config.nominal_joints.segment<3>(0)) - far).norm());
  q.setConstant(std::nan(""));
  EXPECT_TRUE(std::isinf(ik.solve(0, Eigen::Vector3d(std::nan(""), 0, 0), q)));
}

// --- the re-plan -------------------------------------------------------------------------------

double worstZmp(const Plan& plan) {
  double worst = 1e9;
  for (std::size_t i = 0; i < plan.schedule.size(); ++i) {
    if (plan.polygons[i].vertices.empty()) continue;
    for (double t = plan.schedule[i].start + 0.02; t < plan.schedule[i].end - 0.02; t += 0.005) {
      const ComState s = plan.com.at(t);
      const double z = s.p.z() - plan.legs[0].swing.to.z();
      const Eigen::Vector2d zmp(s.p.x() - z * s.a.x() / (9.81 + s.a.z()), s.p.y() - z * s.a.y() / (9.81 + s.a.z()));
      worst = std::min(worst, plan.polygons[i].margin(zmp));
    }
  }
  return worst;
}

// The CoM the plans start from, at random states (the base turning): the point fixed to the base
// at p_BC, its velocity by central differences of that point along u; with the base turning it is
// not the base origin's velocity.
TEST(Planner, TheBaseFixedComMovesWithTheBase) {
  const model::Model& m = robot().model;
  const Eigen::Vector3d p_BC = nominalComOffset(robot());
  std::mt19937 rng(11);
  Eigen::VectorXd q_plus(m.nq), q_minus(m.nq);
  const auto point = [&](const Eigen::VectorXd& q) {
    return Eigen::Vector3d(q.head<3>() + Eigen::Quaterniond(q.segment<4>(3)) * p_BC);
  };
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng), u = test::randomVelocity(m, rng);
    Eigen::Vector3d p, v;
    baseFixedCom(q, u, p_BC, p, v);
    EXPECT_LT((p - point(q)).norm(), 1e-15) << trial;
    const double h = 1e-6;
    model::integrate(m, q, u, h, q_plus);
    model::integrate(m, q, u, -h, q_minus);
    EXPECT_LT((v - (point(q_plus) - point(q_minus)) / (2 * h)).norm(), 1e-8) << trial;
    EXPECT_GT((v - u.head<3>()).norm(), 1e-3) << trial;
  }
}

// The tracker puts the base at p_BC from the plan's CoM; asked to track the CoM, it hands the
// WBC the plan's CoM itself as well.
TEST(PlanTracker, PutsTheBaseOrTheCoMOnThePlan) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(0.4, 0.1);
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  const Eigen::Vector3d p_BC(0.01, -0.005, 0.02);
  const double t = 0.013;
  const ComState c = plan.com.at(t);
  for (bool com : {false, true}) {
    PlanTracker tracker(robot(), p_BC, 0.02, 1.0, 0.001, {}, com);
    wbc::WbcReference ref;
    ASSERT_TRUE(tracker.track(&plan, plan.t0 + t, FeetSensed{}, ref));
    EXPECT_EQ(ref.track_com, com);
    EXPECT_LT((ref.p_WB - (c.p - plan.baseOrientation(t) * p_BC)).norm(), 1e-12);
    EXPECT_LT((ref.p_WC - c.p).norm(), 1e-12);
    EXPECT_LT((ref.v_WC - c.v).norm(), 1e-12);
    EXPECT_LT((ref.a_WC - c.a).norm(), 1e-12);
  }
}

TEST(Planner, ATrotPlanHasReachableFootholdsAndItsZmpOnTheLines) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(0.4, 0.0);
  in.v_com = Eigen::Vector3d(0.4, 0, 0);
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  EXPECT_GT(worstZmp(plan), -0.005);
  int swings = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.legs[leg].swings) continue;
    ++swings;
    // Forward of where it lifted off, by about half a stance of travel either side of the hip.
    EXPECT_GT(plan.legs[leg].foothold.x(), in.feet[leg].x());
    EXPECT_LE(plan.legs[leg].foothold.head<2>().norm(), 1.0);
  }
  EXPECT_EQ(swings, 4);
}

// Turning while walking: every swing's foothold is the weighted mean of its references, computed
// here independently on the exact arc (hips by quadrature of the turning velocity, each hip's
// commanded velocity R(ωt)(v + ω × p_CN)). The robot turns as asked, so the pendulum term is the
// default foothold: the hip the gait's foothold_phase f of the stance after touch-down; the velocity
// reference is half a stance of the hip's velocity ahead of the hip at touch-down.
TEST(Planner, TurningFootholdsFollowTheHipsOnTheExactArc) {
  Planner planner(robot());
  const Eigen::Vector2d v(0.4, 0.05);
  const double w = 1.0;
  for (const double f : {0.0, 0.25, 0.5}) {
    Gait trot = gait("trot");
    trot.foothold_phase = f;
    PlannerInput in = standingInput(robot(), trot);
    in.v_ref = v;
    in.yaw_rate = w;
    in.v_com = Eigen::Vector3d(v.x(), v.y(), 0.0);
    Plan plan;
    planner.plan(in, nullptr, plan);
    ASSERT_TRUE(plan.valid);
    const FootholdWeights& fw = planner.config().foothold_weights;
    const double stance = 0.5 * trot.cycle;
    int checked = 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!plan.legs[leg].swings) continue;
      const Eigen::Vector2d p_CN = in.feet[leg].head<2>() - in.p_com.head<2>();
      auto hipAt = [&](double t) { return hipOnArc(in.p_com.head<2>(), p_CN, v, w, t); };
      const double t = plan.legs[leg].swing.t_touch;
      const Eigen::Vector2d v_hip = Eigen::Rotation2Dd(w * t) * (v + w * Eigen::Vector2d(-p_CN.y(), p_CN.x()));
      const Eigen::Vector2d at_phase = hipAt(t + f * stance), velocity = hipAt(t) + 0.5 * stance * v_hip;
      const Eigen::Vector2d expected = ((fw.default_foothold + fw.pendulum) * at_phase + fw.velocity * velocity) /
                                       (fw.default_foothold + fw.velocity + fw.pendulum);
      EXPECT_LT((plan.legs[leg].foothold.head<2>() - expected).norm(), 1e-6)
          << f << " " << robot().config.legs[leg].name;
      ++checked;
    }
    EXPECT_EQ(checked, 4);
  }
}

// Re-plans come at any phase (in real time always; in lockstep once the submission clock slips a
// period). One a millisecond either side of a contact event cuts the horizon a millisecond past
// the next event: that 1 ms quintic made the SQP diverge (ZMP violation 0.4-14 m, every bound
// re-plan that landed there refused). Each plan here must be valid with its ZMP on its lines.
TEST(Planner, ABoundPlansAtAnyPhaseAroundItsContactEvents) {
  Planner planner(robot());
  for (double event : {0.0, 0.4, 0.5, 0.9}) {
    for (double d : {-0.002, -0.001, 0.0005, 0.001, 0.002, 0.004}) {
      PlannerInput in = standingInput(robot(), gait("bound"));
      in.phase = event + d - std::floor(event + d);
      in.v_ref = Eigen::Vector2d(0.4, 0.0);
      in.v_com = Eigen::Vector3d(0.4, 0, 0);
      Plan plan;
      planner.plan(in, nullptr, plan);
      ASSERT_TRUE(plan.valid) << "phase " << in.phase;
      EXPECT_LT(plan.info.max_violation, 1e-3) << "phase " << in.phase;
    }
  }
}

// The bound's pairs land inward of the hips by the gait's stance_length; the trot's under them.
TEST(Planner, ABoundsFootholdsLandInwardOfTheHips) {
  Planner planner(robot());
  for (const char* name : {"bound", "trot"}) {
    const PlannerInput in = standingInput(robot(), gait(name));  // at rest: every reference agrees
    Plan plan;
    planner.plan(in, nullptr, plan);
    ASSERT_TRUE(plan.valid) << name;
    for (int leg = 0; leg < kLegs; ++leg) {
      ASSERT_TRUE(plan.legs[leg].swings);
      const double x_nominal = in.feet[leg].x() - in.p_com.x();
      EXPECT_NEAR(plan.legs[leg].foothold.x() - in.p_com.x(), gait(name).stance_length * x_nominal, 2e-3)
          << name << " leg " << leg;
      EXPECT_NEAR(plan.legs[leg].foothold.y(), in.feet[leg].y(), 2e-3) << name << " leg " << leg;
    }
  }
}

// A CoM that has sagged more than max_overshoot below its height still gets a plan: the overshoot
// it starts with is not the plan's. Refused, a sagging bound ran off the end of its last plan.
TEST(Planner, ACoMFarBelowItsHeightStillGetsAPlanBackUp) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  const double nominal = in.p_com.z();
  in.p_com.z() -= 0.1;
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  EXPECT_GT(plan.info.overshoot, PlannerConfig{}.max_overshoot);       // the case the rule is for
  EXPECT_GT(plan.com.at(plan.duration()).p.z(), in.p_com.z() + 0.05);  // and it rises toward the height
  EXPECT_LT(plan.com.at(plan.duration()).p.z(), nominal + 0.02);
}

// The reach uses each hip's measured height above where its foot last stood: a
// crouched robot, hips 8 cm lower over the same feet, reaches further, a leg whose ground is 3 cm
// lower less far, and the speed cap follows the closed form sqrt(l² − h²) of the reach circle at
// the hips' mean height. The leg length l is the hip pitch joint to the foot's centre with every joint
// at zero (the a30's legs hang straight down there).
TEST(Planner, TheHipsMeasuredHeightsSetTheReachAndSoTheSpeedCap) {
  const model::Model& m = robot().model;
  model::Data zero(m);
  Eigen::VectorXd q = robot().nominalConfiguration();
  q.tail(m.nj).setZero();
  model::forwardKinematics(m, zero, q);
  double l = 1e9;
  for (int leg = 0; leg < kLegs; ++leg) {
    const model::Leg& g = robot().config.legs[leg];
    l = std::min(l, zero.p_AB[m.joint_body[g.joints[1]]].z() - (zero.p_WF[g.foot_frame].z() - zero.p_WA.z()));
  }
  l *= PlannerConfig{}.reach_fraction;
  const Gait& trot = gait("trot");
  const double stance = (1.0 - std::fmod(trot.touch_down[0] - trot.lift_off[0] + 1.0, 1.0)) * trot.cycle;
  const double r_foot = model::footCentreHeight(robot().config);

  Planner planner(robot());
  for (const auto& [crouch, step] : {std::pair{0.0, 0.0}, std::pair{0.08, 0.0}, std::pair{0.0, 0.03}}) {
    PlannerInput in = standingInput(robot(), trot);
    in.p_com.z() -= crouch;
    for (Eigen::Vector3d& p : in.p_WH) p.z() -= crouch;
    in.feet[0].z() -= step;  // the left front stands 3 cm lower
    in.ground_feet[0].z() -= step;
    in.v_ref = Eigen::Vector2d(10.0, 0.0);  // beyond reach: the cap is what the plan keeps
    Plan plan;
    planner.plan(in, nullptr, plan);
    ASSERT_TRUE(plan.valid) << crouch << " " << step;
    double h_mean = 0.0;
    for (int leg = 0; leg < kLegs; ++leg) {
      const double h = in.p_WH[leg].z() - in.ground_feet[leg].z() - r_foot;
      EXPECT_NEAR(plan.hip_heights[leg], h, 1e-9) << leg;
      h_mean += h / kLegs;
    }
    const double cap = PlannerConfig{}.speed_margin * 2.0 * std::sqrt(l * l - h_mean * h_mean) / stance;
    EXPECT_NEAR(plan.v_ref_world.norm(), cap, 1e-9) << crouch << " " << step;
  }
}

// The knots' joint angles put the feet where the plan says, for the base where the plan says.
// The largest distance between a plan's foot targets and where its joint targets put the feet
// through the model's forward kinematics, with the base where the plan puts it (its CoM through
// the nominal offset, at the plan's base orientation).
double worstKnotError(const Plan& plan, const PlannerInput& in) {
  const model::Model& m = robot().model;
  model::Data data(m);
  Eigen::VectorXd q = robot().nominalConfiguration();
  model::forwardKinematics(m, data, q);
  const Eigen::Vector3d p_BC = model::centerOfMass(m, data, q) - q.head<3>();
  double worst = 0;
  for (const JointKnot& k : plan.knots) {
    const Eigen::Quaterniond Q(plan.baseOrientation(k.t));
    q.head<3>() = plan.com.at(k.t).p - Q * p_BC;
    q.segment<4>(3) = Q.coeffs();
    q.tail(12) = k.q;
    model::forwardKinematics(m, data, q);
    for (int leg = 0; leg < kLegs; ++leg) {
      Eigen::Vector3d target = plan.foot(leg, k.t, in.feet).p;
      target.z() += robot().config.foot_radius;
      worst = std::max(worst, (data.p_WF[robot().config.legs[leg].foot_frame] - target).norm());
    }
  }
  return worst;
}

TEST(Planner, JointTargetsReproduceTheFootTargetsThroughTheModel) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("walking_trot"));
  in.v_ref = Eigen::Vector2d(0.3, 0.1);
  in.yaw_rate = 0.2;
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  ASSERT_GT(plan.knots.size(), 10u);
  EXPECT_LT(plan.base_slope.norm(), 1e-12) << "flat ground, level base";
  EXPECT_LT(worstKnotError(plan, in), 1e-4);
}

TEST(Planner, OnASlopeTheFootholdsLandOnItAndTheBaseTiltsToIt) {
  // The robot stands on a plane rising 10 % ahead and 4 % to the right; its CoM is as high above
  // the ground under it as on the flat.
  const Eigen::Vector2d g(0.10, -0.04);
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  for (Eigen::Vector3d& f : in.feet) f.z() += g.dot(f.head<2>());
  in.ground_feet = in.feet;
  in.p_com.z() += g.dot(in.p_com.head<2>());
  in.v_ref = Eigen::Vector2d(0.3, 0.0);
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  EXPECT_LT((plan.terrain.gradient - g).norm(), 1e-4);
  EXPECT_LT((plan.base_slope - g).norm(), 1e-4) << "no plan before: the base tilts at once";
  int swings = 0;
  for (const LegPlan& l : plan.legs) {
    if (!l.swings) continue;
    ++swings;
    EXPECT_NEAR(l.foothold.z(), g.dot(l.foothold.head<2>()), 1e-4);
  }
  EXPECT_EQ(swings, 4);
  EXPECT_LT(worstKnotError(plan, in), 1e-4);
  // The WBC's friction pyramids and control frame stand on the same ground.
  PlanTracker tracker(robot(), Eigen::Vector3d::Zero(), 0.02, 1.0, 0.0025);
  wbc::WbcReference ref;
  ASSERT_TRUE(tracker.track(&plan, plan.t0 + 0.01, FeetSensed{}, ref));
  EXPECT_LT((ref.terrain_normal - Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized()).norm(), 1e-4);

  // A foot that stepped 10 cm down: the feet are on no plane, and the ground is level at the
  // stance feet's mean height, as the planner has no better guess.
  PlannerInput step = standingInput(robot(), gait("trot"));
  step.ground_feet[0].z() -= 0.1;
  step.feet[0].z() -= 0.1;
  Plan on_step;
  planner.plan(step, nullptr, on_step);
  ASSERT_TRUE(on_step.valid);
  EXPECT_LT(on_step.terrain.gradient.norm(), 1e-12);
  double z = 0;
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (on_step.schedule.front().stance[leg]) z += step.feet[leg].z(), ++n;
  ASSERT_GT(n, 0);
  EXPECT_NEAR(on_step.terrain.height, z / n, 1e-9);
  for (const LegPlan& l : on_step.legs) {
    if (l.swings) {
      EXPECT_NEAR(l.foothold.z(), z / n, 1e-9);
    }
  }

  // Straddling a step at 0.3 m/s, the front feet 10 cm down, 10 cm behind their nominal place,
  // and the hind ones up: the four lie on one plane, tilted 10° (on a shorter robot more), that
  // runs on down ahead of the front feet. The base's slope, low-passed, is still level from the
  // plan before: a foothold is put no lower than the lowest foot along that slope. The touch-down
  // search takes a foot on down to ground lower still; one the plan puts under the ground is
  // driven into it.
  PlannerInput straddle = standingInput(robot(), gait("trot"));
  straddle.v_ref = Eigen::Vector2d(0.3, 0.0);
  straddle.v_com.x() = 0.3;
  double z_lowest = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (straddle.feet[leg].x() > straddle.p_com.x()) straddle.feet[leg] -= Eigen::Vector3d(0.1, 0.0, 0.1);
    z_lowest = std::min(z_lowest, straddle.feet[leg].z());
  }
  straddle.ground_feet = straddle.feet;
  auto footholdsAgainstThePlane = [](const Plan& p, double floor, int& below, int& on_plane) {
    below = on_plane = 0;
    for (const LegPlan& l : p.legs) {
      if (!l.swings) continue;
      const double on = p.terrain.heightAt(l.foothold.head<2>());
      if (on < floor) {
        EXPECT_LT(on, floor - 0.02) << "the plane lies well below the low ground there";
        EXPECT_NEAR(l.foothold.z(), floor, 1e-12);
        ++below;
      } else {
        EXPECT_NEAR(l.foothold.z(), on, 1e-12);
        ++on_plane;
      }
    }
  };
  Plan across;
  planner.plan(straddle, &on_step, across);  // on_step: level, and at the same time (no low-pass yet)
  ASSERT_TRUE(across.valid);
  ASSERT_LT(across.terrain.gradient.x(), -0.1) << "the feet fit one plane, rising to the hind feet";
  EXPECT_LT(across.terrain.residual, 1e-3);
  EXPECT_LT(across.base_slope.norm(), 1e-12);
  int below = 0, on_plane = 0;
  footholdsAgainstThePlane(across, z_lowest, below, on_plane);
  EXPECT_EQ(below, 2) << "the front footholds lie ahead of the front feet";
  EXPECT_EQ(on_plane, 2);
  // The same plane from a stand on it (the base tilts to it at once): a slope, whose footholds
  // stay on it, below the front feet.
  Plan on_slope;
  planner.plan(straddle, nullptr, on_slope);
  ASSERT_TRUE(on_slope.valid);
  EXPECT_LT((on_slope.base_slope - on_slope.terrain.gradient).norm(), 1e-12);
  footholdsAgainstThePlane(on_slope, -1.0, below, on_plane);
  EXPECT_EQ(on_plane, 4);
  int under_the_feet = 0;
  for (const LegPlan& l : on_slope.legs) under_the_feet += l.swings && l.foothold.z() < z_lowest - 0.02;
  EXPECT_EQ(under_the_feet, 2);

  // The next plan, 50 ms on, from ground that looks level: the tilt follows through the low-pass.
  PlannerInput level = advanceAlongPlan(plan, in, 0.05);
  for (Eigen::Vector3d& f : level.ground_feet) f.z() = 0.0;
  Plan next;
  planner.plan(level, &plan, next);
  ASSERT_TRUE(next.valid);
  const double a = 0.05 / planner.config().terrain_filter;
  EXPECT_LT((next.base_slope - (1 - a) * plan.base_slope).norm(), 1e-6);
}

TEST(Planner, ARequestBeyondReachGivesTheNearestFeasiblePlan) {
  Planner planner(robot());
  // Too fast: 10 m/s asked of a trot. The command is capped at what the legs reach.
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(10.0, 0.0);
  Plan plan;
  ASSERT_NO_THROW(planner.plan(in, nullptr, plan));
  ASSERT_TRUE(plan.valid);
  EXPECT_LT(plan.v_ref_world.norm(), 3.0);
  // From standstill to the cap within one cycle: the softened first samples may leave the line
  // by millimetres, never by more.
  EXPECT_GT(worstZmp(plan), -0.01);
  // Too far: a CoM 1 m higher than the legs can stand. The height is capped at what they
  // reach: the CoM stays within a few cm of the nominal height and the knots inside the joint
  // limits.
  in.v_ref = Eigen::Vector2d(0.2, 0.0);
  const double nominal_z = in.p_com.z();
  in.height = 1.5;
  ASSERT_NO_THROW(planner.plan(in, nullptr, plan));
  ASSERT_TRUE(plan.valid);
  EXPECT_LE(plan.info.overshoot, PlannerConfig{}.max_overshoot);
  for (double t = 0; t < plan.duration(); t += 0.01) EXPECT_LT(plan.com.at(t).p.z(), nominal_z + 0.08) << t;
  const auto& cfg = robot().config;
  for (const JointKnot& k : plan.knots)
    for (int j = 0; j < 12; ++j) {
      EXPECT_GE(k.q[j], cfg.joint_limits[j].q_min - 1e-9);
      EXPECT_LE(k.q[j], cfg.joint_limits[j].q_max + 1e-9);
    }
  // Nonsense in: no plan, no exception.
  in.v_ref.x() = std::nan("");
  planner.plan(in, nullptr, plan);
  EXPECT_FALSE(plan.valid);
}

// Re-planning every 50 ms from the plan's own prediction (perfect tracking) through a gait
// change: the CoM, foot and joint references continue without a jump at every hand-over.
// The lift-off times the controller ramps loads by, against the schedule read independently.
TEST(Planner, NextLiftOffIsWhereTheScheduleFirstHasTheLegUp) {
  Planner planner(robot());
  const PlannerInput in = standingInput(robot(), gait("trot"));
  Plan plan;
  planner.plan(in, nullptr, plan);
  ASSERT_TRUE(plan.valid);
  for (int leg = 0; leg < kLegs; ++leg) {
    for (double t = 0.0; t < plan.duration(); t += 0.013) {
      double expected = std::numeric_limits<double>::infinity();
      for (double u = t; u < plan.duration() + 1.0; u += 1e-4)
        if (!plan.inStance(leg, u)) {
          expected = u;
          break;
        }
      if (!std::isfinite(expected)) {
        EXPECT_FALSE(std::isfinite(plan.nextLiftOff(leg, t)));
      } else {
        EXPECT_NEAR(plan.nextLiftOff(leg, t), expected, 2e-4) << leg << " at " << t;
      }
    }
  }
}

// A trot planned from standing; returns a leg that lands early in it (and stays down 0.3 s), -1 if none.
int trotFromStanding(Plan& plan) {
  Planner planner(robot());
  planner.plan(standingInput(robot(), gait("trot")), nullptr, plan);
  if (!plan.valid) return -1;
  for (int leg = 0; leg < kLegs; ++leg)
    if (plan.legs[leg].swings && plan.inStance(leg, plan.legs[leg].swing.t_touch + 0.3)) return leg;
  return -1;
}

// A foot the plan puts down that has not landed searches for the ground below its foothold:
// unloaded (a swing foot in the reference), straight down at the search speed, until it stops
// moving down, its leg's reach ends, or it has gone the whole depth; then it is loaded from zero.
TEST(PlanTracker, AFootPlannedDownThatHasNotLandedSearchesStraightDownUntilItStops) {
  Plan plan;
  const int f = trotFromStanding(plan);
  ASSERT_GE(f, 0);
  const double t_touch = plan.legs[f].swing.t_touch, dt = 0.001;
  const Eigen::Vector3d p_foothold = model::footCentre(robot().config, plan.legs[f].swing.to);

  // Runs the tracker across the touch-down with the foot following its reference down to the
  // ground `ground_below` under the foothold (moving at the search speed, at rest there); the
  // hip `hip_above` over the foothold. Returns the time the reference first has the foot down.
  auto landing = [&](const TouchDownSearch& search, double ground_below, double hip_above) {
    PlanTracker tracker(robot(), Eigen::Vector3d::Zero(), 0.04, 10.0, dt, search);
    wbc::WbcReference ref;
    FeetSensed feet;
    for (int leg = 0; leg < kLegs; ++leg) feet.p_WH[leg] = p_foothold + Eigen::Vector3d(0, 0, hip_above);
    double z_foot = p_foothold.z();
    Eigen::Vector3d from = p_foothold;  // the swing's last target
    for (double t = 0.0; t < t_touch + 0.3; t += dt) {
      const bool on_ground = z_foot <= p_foothold.z() - ground_below + 1e-12;
      feet.v_WF[f].z() = tracker.searching(f) && !on_ground ? -search.speed : 0.0;
      EXPECT_TRUE(tracker.track(&plan, plan.t0 + t, feet, ref));
      if (ref.stance[f] && t >= t_touch - 1e-9) {
        EXPECT_LT(ref.load[f], 1e-9) << "loaded from zero";
        EXPECT_TRUE(tracker.plannedStance()[f]);
        return t;
      }
      if (t >= t_touch + 1e-9) {
        EXPECT_TRUE(tracker.searching(f)) << t;
        EXPECT_FALSE(tracker.plannedStance()[f]);
        const double depth = std::min(search.speed * (t - t_touch), search.depth);
        EXPECT_NEAR(ref.p_foot[f].z(), from.z() - depth, 1e-9) << t;
        EXPECT_NEAR((ref.p_foot[f] - from).head<2>().norm(), 0.0, 1e-9) << "straight down";
        EXPECT_NEAR(ref.v_foot[f].z(), -search.speed, 1e-9);
        z_foot = std::max(ref.p_foot[f].z(), p_foothold.z() - ground_below);
      } else if (!ref.stance[f]) {
        from = ref.p_foot[f];
      }
    }
    return std::numeric_limits<double>::infinity();
  };
  EXPECT_LT((swingState(plan.legs[f].swing, t_touch - dt).p - plan.legs[f].swing.to).norm(), 1e-4)
      << "the search starts at the foothold";
  TouchDownSearch search;
  search.speed = 1.0;
  search.depth = 0.1;
  const double far = 10.0;  // a hip no reach limit reaches
  // The ground 4 cm down: found when the foot stops (the first tick it is at rest after `settle`).
  EXPECT_NEAR(landing(search, 0.04, far), t_touch + 0.04 + dt, 1.5 * dt);
  // Level ground where planned: down once `settle` has shown it at rest.
  EXPECT_NEAR(landing(search, 0.0, far), t_touch + search.settle, 1.5 * dt);
  // No ground within the depth: down, as planned without a search, when it is used up.
  EXPECT_NEAR(landing(search, 1.0, far), t_touch + search.depth / search.speed, 1.5 * dt);
  // The leg's reach ends 2 cm below the foothold: down there.
  search.max_leg_length = 0.5;
  search.reach = 1.0;
  EXPECT_NEAR(landing(search, 1.0, 0.48), t_touch + 0.02, 1.5 * dt);
  // No search: down at the planned touch-down.
  search.depth = 0.0;
  EXPECT_NEAR(landing(search, 1.0, far), t_touch, 1.5 * dt);
}

// A leg that reaches its length before the ground takes the base down: its foot is held at the
// reach (moving down with its hip), the base's reference goes below the plan at lower_speed, and
// the foot has landed once the ground holds it landed_gap above where the reach would put it.
// The hips here follow the base's reference exactly; the ground is 4 cm below the foothold and
// the reach ends 2 cm below it.
TEST(PlanTracker, ALegAtItsReachTakesTheBaseDownUntilTheGroundHoldsItsFoot) {
  Plan plan;
  const int f = trotFromStanding(plan);
  ASSERT_GE(f, 0);
  const double t_touch = plan.legs[f].swing.t_touch, dt = 0.001;
  const Eigen::Vector3d p_foothold = model::footCentre(robot().config, plan.legs[f].swing.to);
  TouchDownSearch search;
  search.speed = 1.0;
  search.depth = 0.2;
  search.max_leg_length = 0.5;
  search.reach = 1.0;
  search.lower_speed = 0.5;
  search.lower_max = 0.1;

  // Tracks the plan with `s` (into `tracker`) across the touch-down; returns the time the foot is
  // first down in the reference, checking the reference on the way.
  auto landing = [&](const TouchDownSearch& s, double ground_below, std::optional<PlanTracker>& tracker) {
    tracker.emplace(robot(), Eigen::Vector3d::Zero(), 0.04, 10.0, dt, s);
    wbc::WbcReference ref;
    FeetSensed feet;
    const double hip_above = 0.48, z_ground = p_foothold.z() - ground_below;
    double z_foot = p_foothold.z(), reached_at = std::numeric_limits<double>::infinity();
    double z_from = p_foothold.z();  // the swing's last target, where the search starts
    for (double t = 0.0; t < t_touch + 0.3; t += dt) {
      // The other feet land where planned, at rest under hips well within reach.
      for (int leg = 0; leg < kLegs; ++leg) {
        feet.p_WF[leg] = model::footCentre(robot().config, plan.legs[leg].swing.to);
        feet.p_WH[leg] = feet.p_WF[leg] + Eigen::Vector3d(0, 0, 0.3);
      }
      feet.p_WH[f] = p_foothold + Eigen::Vector3d(0, 0, hip_above - tracker->lowered());
      feet.p_WF[f] = Eigen::Vector3d(p_foothold.x(), p_foothold.y(), z_foot);
      const double lowered_before = tracker->lowered();
      EXPECT_TRUE(tracker->track(&plan, plan.t0 + t, feet, ref));
      const double z_plan = plan.com.at(t).p.z();  // p_BC = 0: the base is the CoM
      EXPECT_NEAR(ref.p_WB.z(), z_plan - tracker->lowered(), 1e-12) << t;
      if (ref.stance[f] && t >= t_touch - 1e-9) {
        EXPECT_LT(ref.load[f], 1e-9) << "loaded from zero";
        return t;
      }
      if (t >= t_touch + 1e-9) {
        EXPECT_TRUE(tracker->searching(f)) << t;
        if (!tracker->searching(f)) return -1.0;
        const double z_free = z_from - s.speed * (t - t_touch);
        const double z_reach = p_foothold.z() - 0.02 - lowered_before;  // the hip came down by the lowering
        if (z_free > z_reach + 1e-9) {
          EXPECT_NEAR(ref.p_foot[f].z(), z_free, 1e-9) << t;
          EXPECT_EQ(tracker->lowered(), 0.0) << "no lowering before the reach ends " << t;
        } else {
          reached_at = std::min(reached_at, t);
          EXPECT_NEAR(ref.p_foot[f].z(), z_reach, 1e-9) << "held at the reach " << t;
          EXPECT_NEAR(tracker->lowered(), std::min(s.lower_max, s.lower_speed * (t - reached_at + dt)), 1e-9) << t;
        }
        // The foot follows its target down to the ground; its velocity from the step it made.
        const double z_next = std::max(ref.p_foot[f].z(), z_ground);
        feet.v_WF[f].z() = (z_next - z_foot) / dt;
        z_foot = z_next;
      } else if (!ref.stance[f]) {
        z_from = ref.p_foot[f].z();
        z_foot = z_from;
      }
    }
    return std::numeric_limits<double>::infinity();
  };
  std::optional<PlanTracker> tracker;
  // The reach ends at 2 cm, the ground is at 4: the hip must come down 2 cm for the foot to meet
  // it (40 ms at 0.5 m/s) and 2 cm more for the ground to hold the foot landed_gap up (40 ms).
  const double t_reach = t_touch + 0.02;
  EXPECT_NEAR(landing(search, 0.04, tracker), t_reach + 0.04 + search.landed_gap / search.lower_speed, 2.5 * dt);
  const double lowered = tracker->lowered();
  EXPECT_NEAR(lowered, 0.02 + search.landed_gap, 2 * search.lower_speed * dt);
  // Down, the lowering holds; a new plan that reads the same motion carries it on unchanged, and
  // one that starts where the base's reference is (a re-plan from the state measured) ends it.
  wbc::WbcReference ref;
  FeetSensed feet;
  const double now = plan.t0 + t_touch + 0.2;
  ASSERT_TRUE(tracker->track(&plan, now, feet, ref));
  EXPECT_EQ(tracker->lowered(), lowered);
  const double z_ref = ref.p_WB.z();
  Plan same = plan;
  same.t0 += 1e-9;
  ASSERT_TRUE(tracker->track(&same, now, feet, ref));
  EXPECT_NEAR(tracker->lowered(), lowered, 1e-6);
  EXPECT_NEAR(ref.p_WB.z(), z_ref, 1e-6);
  Plan below = plan;
  below.t0 += 2e-9;
  for (ComPlanSegment& seg : below.com.segments) seg.alpha(2, 5) -= lowered;  // η(t) = [t⁵ … t 1]
  below.com.p0.z() -= lowered;
  ASSERT_TRUE(tracker->track(&below, now, feet, ref));
  EXPECT_NEAR(tracker->lowered(), 0.0, 1e-6);
  EXPECT_NEAR(ref.p_WB.z(), z_ref, 1e-6);
  // With at most 1 cm of lowering and the ground out of reach, the foot is loaded where the
  // lowering ends, as without one: at the reach once the base is 1 cm down.
  TouchDownSearch short_lowering = search;
  short_lowering.lower_max = 0.01;
  EXPECT_NEAR(landing(short_lowering, 1.0, tracker), t_reach + 0.01 / search.lower_speed + dt, 2.5 * dt);
  // Without lowering it is loaded where the reach ends.
  TouchDownSearch plain = search;
  plain.lower_speed = 0.0;
  EXPECT_NEAR(landing(plain, 0.04, tracker), t_reach, 1.5 * dt);
}

// The gait clock: phase advances by dt / cycle; a requested gait starts after the transition's
// full stance, from phase 0, whatever the step size.
TEST(Planner, TheGaitClockAdvancesAndSwitchesAtTheCycleEnd) {
  for (double dt : {0.001, 0.013, 0.05}) {
    PlannerInput in;
    in.gait = &gait("trot");
    in.next = &gait("static_walk");
    in.phase = 0.9;
    double t = 0.0;
    const double end = (1.0 - 0.9) * gait("trot").cycle;
    const double pause = transitionPause(gait("trot"), gait("static_walk"));
    while (in.gait == &gait("trot")) {
      advanceGaitClock(in, dt);
      t += dt;
    }
    EXPECT_GE(t, end - 1e-9);
    EXPECT_LT(t, end + dt + 1e-9);
    // Time since the cycle end is in the pause or, past it, in the new gait's phase.
    EXPECT_NEAR(pause - in.stance_lead + in.phase * gait("static_walk").cycle, t - end, 1e-9) << dt;
    EXPECT_EQ(in.next, nullptr);
  }
}

TEST(Planner, ReplansAndTransitionsContinueWithoutJumps) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(0.3, 0.0);
  Plan prev, next;
  planner.plan(in, nullptr, prev);
  ASSERT_TRUE(prev.valid);
  const double tau = 0.05;
  double worst_p = 0, worst_foot = 0, worst_q = 0, lead_seen = 0;
  for (int i = 1; i <= 30; ++i) {
    PlannerInput nin = advanceAlongPlan(prev, in, tau);
    const ComState s = prev.com.at(tau);
    if (i == 5) nin.next = &gait("walking_trot");
    planner.plan(nin, &prev, next);
    ASSERT_TRUE(next.valid) << i;
    lead_seen = std::max(lead_seen, nin.stance_lead);
    worst_p = std::max(worst_p, (next.com.at(0).p - s.p).norm());
    for (int leg = 0; leg < kLegs; ++leg)
      worst_foot = std::max(worst_foot, (next.foot(leg, 0, nin.feet).p - nin.feet[leg]).norm());
    Eigen::VectorXd qa(12), qb(12);
    prev.jointTargets(tau, qa);
    next.jointTargets(0, qb);
    worst_q = std::max(worst_q, (qa - qb).lpNorm<Eigen::Infinity>());
    std::swap(prev, next);
    in = nin;
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_foot, 1e-9);
  EXPECT_LT(worst_q, 0.05);
  EXPECT_EQ(in.gait, &gait("walking_trot")) << "the transition happened";
  // Through the full stance between the gaits (the longer of the two, ≥ 0.15 s).
  EXPECT_GT(lead_seen, transitionPause(gait("trot"), gait("walking_trot")) - tau - 1e-9);
}

// The path regularizer goes on along the previous plan's path (here integrated on its arc
// numerically, independently of arcDisplacement), moved to within path_memory of the CoM; it
// starts at the CoM with no memory, no previous plan, or one past its horizon.
TEST(Planner, TheRegularizerGoesOnAlongThePreviousPathWithinItsMemory) {
  Planner planner(robot());
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(0.4, 0.1);
  in.yaw_rate = 0.8;
  in.v_com = Eigen::Vector3d(0.4, 0.1, 0);
  Plan prev, next;
  planner.plan(in, nullptr, prev);
  ASSERT_TRUE(prev.valid);
  EXPECT_LT((prev.path_start - in.p_com.head<2>()).norm(), 1e-12);
  const double tau = 0.05, memory = PlannerConfig{}.path_memory;
  const Eigen::Vector2d on_path =
      hipOnArc(prev.path_start, Eigen::Vector2d::Zero(), Eigen::Rotation2Dd(prev.yaw0).inverse() * prev.v_ref_world,
               prev.yaw_rate, tau);
  const Eigen::Vector2d along(std::cos(prev.yaw0 + 0.3), std::sin(prev.yaw0 + 0.3));
  for (const double off : {0.4, 0.9, 3.0}) {  // × path_memory, the CoM off the path
    PlannerInput nin = advanceAlongPlan(prev, in, tau);
    nin.p_com.head<2>() = on_path + off * memory * along;
    planner.plan(nin, &prev, next);
    ASSERT_TRUE(next.valid) << off;
    const Eigen::Vector2d expected = off <= 1.0 ? on_path : Eigen::Vector2d(nin.p_com.head<2>() - memory * along);
    EXPECT_LT((next.path_start - expected).norm(), 1e-6) << off;
  }
  PlannerInput late = advanceAlongPlan(prev, in, tau);
  late.p_com.head<2>() = on_path + 0.5 * memory * along;
  late.time = prev.t0 + prev.duration() + 0.01;
  planner.plan(late, &prev, next);
  ASSERT_TRUE(next.valid);
  EXPECT_LT((next.path_start - late.p_com.head<2>()).norm(), 1e-12) << "past its horizon";
  PlannerConfig forgetful;
  forgetful.path_memory = 0.0;
  Planner planner0(robot(), forgetful);
  PlannerInput nin = advanceAlongPlan(prev, in, tau);
  nin.p_com.head<2>() = on_path + 0.5 * memory * along;
  planner0.plan(nin, &prev, next);
  ASSERT_TRUE(next.valid);
  EXPECT_LT((next.path_start - nin.p_com.head<2>()).norm(), 1e-12) << "no memory";
}

// What the memory is for: a robot that runs 2 mm further than each plan asks in every re-plan
// interval (as a trot whose CoM the WBC tracks did) still travels at the command on average,
// where re-plans that forget carry the excess on. Replayed offline, each input where the plan
// said plus the excess.
TEST(Planner, ReplansWithMemoryHoldTheCommandedSpeedAgainstAPersistentExcess) {
  const double tau = 0.05, excess = 0.002, v = 0.5;
  const int n = 60;
  auto drift = [&](double memory) {
    PlannerConfig config;
    config.path_memory = memory;
    Planner planner(robot(), config);
    PlannerInput in = standingInput(robot(), gait("trot"));
    in.v_ref = Eigen::Vector2d(v, 0.0);
    in.v_com = Eigen::Vector3d(v, 0, 0);
    const double x0 = in.p_com.x();
    Plan prev, next;
    planner.plan(in, nullptr, prev);
    EXPECT_TRUE(prev.valid);
    for (int i = 1; i <= n; ++i) {
      PlannerInput nin = advanceAlongPlan(prev, in, tau);
      nin.p_com.x() += excess;
      planner.plan(nin, &prev, next);
      EXPECT_TRUE(next.valid) << i;
      if (!next.valid) return 1.0;
      std::swap(prev, next);
      in = nin;
    }
    return in.p_com.x() - x0 - v * n * tau;  // ahead of the command
  };
  const double forgetting = drift(0.0), remembering = drift(PlannerConfig{}.path_memory);
  EXPECT_GT(forgetting, 0.5 * n * excess) << "the case the memory is for";
  EXPECT_LT(std::abs(remembering), PlannerConfig{}.path_memory) << forgetting << " " << remembering;
}

// A swing's apex is its gait's share of the robot's swing height, by the gait the foot lifts off
// in: through a change from the trot to the bound, legs still swinging in the trot keep theirs
// while the others' next swings, in the bound, are lower, and no foot target jumps.
TEST(Planner, ASwingsHeightIsThatOfTheGaitItLiftsOffIn) {
  Planner planner(robot());
  const double h = robot().config.gains.swing_height;
  const double trot = gait("trot").swing_height * h, bound = gait("bound").swing_height * h;
  ASSERT_LT(bound, trot - 0.01);
  PlannerInput in = standingInput(robot(), gait("trot"));
  in.v_ref = Eigen::Vector2d(0.3, 0.0);
  Plan prev, next;
  planner.plan(in, nullptr, prev);
  ASSERT_TRUE(prev.valid);
  const double tau = 0.02;
  double worst_foot = 0;
  int mixed = 0, bounding = 0;
  for (int i = 1; i <= 60; ++i) {
    PlannerInput nin = advanceAlongPlan(prev, in, tau);
    if (i == 3) nin.next = &gait("bound");
    planner.plan(nin, &prev, next);
    ASSERT_TRUE(next.valid) << i;
    int high = 0, low = 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      worst_foot = std::max(worst_foot, (next.foot(leg, 0, nin.feet).p - nin.feet[leg]).norm());
      if (!next.legs[leg].swings) continue;
      const SwingSpec& sw = next.legs[leg].swing;
      high += sw.height == trot;
      low += sw.height == bound;
      EXPECT_TRUE(sw.height == trot || sw.height == bound) << i << " leg " << leg << ": " << sw.height;
      if (sw.t_lift <= 0.0 && prev.legs[leg].swings) { EXPECT_EQ(sw.height, prev.legs[leg].swing.height) << i; }
      if (nin.next == nullptr && nin.gait == &gait("trot")) { EXPECT_EQ(sw.height, trot) << i; }
      if (nin.gait == &gait("bound") && sw.t_lift > 0.0) { EXPECT_EQ(sw.height, bound) << i; }
    }
    mixed += high > 0 && low > 0;
    bounding += nin.gait == &gait("bound") && low == 4;
    std::swap(prev, next);
    in = nin;
  }
  EXPECT_EQ(in.gait, &gait("bound")) << "the transition happened";
  EXPECT_GT(mixed, 0) << "no plan had the trot's swings beside the bound's";
  EXPECT_GT(bounding, 0);
  EXPECT_LT(worst_foot, 1e-9);
}

// --- the thread ------------------------------------------------------------------------------

struct Stamped {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 64> copies{};
};

TEST(TripleBuffer, TheReaderOnlyEverSeesWholeAndNewerValues) {
  TripleBuffer<Stamped> buf;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t s = 1; s <= 200000; ++s) {
      Stamped& w = buf.writeSlot();
      w.seq = s;
      w.copies.fill(s);
      buf.publish();
    }
    done = true;
  });
  std::uint64_t last = 0, updates = 0;
  bool torn = false, backwards = false;
  for (;;) {
    const bool finished = done.load();  // read before update(): nothing fresh after it = all seen
    if (!buf.update()) {
      if (finished) break;
      continue;
    }
    ++updates;
    const Stamped& r = buf.read();
    for (std::uint64_t c : r.copies) torn |= c != r.seq;
    backwards |= r.seq < last;
    last = r.seq;
  }
  writer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_GT(updates, 0u);
  EXPECT_EQ(buf.read().seq, 200000u) << "the last value published is the last one read";
}

TEST(PlannerThread, PublishesGoodPlansAndKeepsTheLastOneWhenAPlanFailsOrIsLate) {
  Planner planner(robot());
  PlannerThread thread(planner, 0.01);
  PlannerInput in = standingInput(robot(), gait("trot"));
  EXPECT_EQ(thread.latest(), nullptr);
  EXPECT_FALSE(thread.step()) << "no input yet";
  thread.submit(in);
  ASSERT_TRUE(thread.step());
  const Plan* good = thread.latest();
  ASSERT_NE(good, nullptr);
  ASSERT_TRUE(good->valid);
  const double t0 = good->t0;
  // A failing plan: the last good one stays.
  PlannerInput bad = in;
  bad.time = 1.0;
  bad.p_com.x() = std::nan("");
  thread.submit(bad);
  ASSERT_TRUE(thread.step());
  ASSERT_NE(thread.latest(), nullptr);
  EXPECT_EQ(thread.latest()->t0, t0);
  EXPECT_EQ(thread.stats().failed, 1u);

  // A late plan (the thread's deadline 1 ns): dropped the same way.
  PlannerThread strict(planner, 0.01);
  strict.submit(in);
  strict.start(1e-9);
  for (int i = 0; i < 500 && strict.stats().late == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  strict.stop();
  EXPECT_EQ(strict.latest(), nullptr);
  EXPECT_EQ(strict.stats().late, 1u);
}

TEST(PlannerThread, RunsBesideALoopThatNeverWaitsOrAllocates) {
  Planner planner(robot());
  PlannerThread thread(planner, 0.02);
  PlannerInput in = standingInput(robot(), gait("trot"));
  thread.submit(in);
  thread.start(2.0);
  const Plan* p = nullptr;
  for (int i = 0; i < 500 && p == nullptr; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    p = thread.latest();
  }
  ASSERT_NE(p, nullptr);
  // The loop side: submit and take, a thousand times, counting heap allocations.
  if (test::allocationCountingAvailable()) {
    std::size_t allocations = 0;
    for (int i = 0; i < 1000; ++i) {
      in.time = 0.001 * i;
      test::AllocationScope scope;
      thread.submit(in);
      const Plan* q = thread.latest();
      allocations += scope.count();
      ASSERT_NE(q, nullptr);
    }
    EXPECT_EQ(allocations, 0u);
  }
  thread.stop();
  EXPECT_GT(thread.stats().published, 0u);
}

}  // namespace
}  // namespace pronk::planning
