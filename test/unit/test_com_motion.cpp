// CoM motion plans from both solvers, checked against what they must satisfy: the textbook ZMP
// inside the support polygons (dense in time, not only at the constraint samples), the initial
// state, continuity at every junction, ballistic flights, and the nearest plan for a request
// beyond reach.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/common/error.hpp"
#include "core/planning/com_motion.hpp"
#include "core/planning/com_spline.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::planning {
namespace {

const Eigen::Vector3d kG(0, 0, -9.81);

const Gait& gait(const char* name) {
  static const GaitLibrary lib = loadGaits(test::sourceDir() + "/config/gaits.yaml");
  const Gait* g = lib.find(name);
  if (g == nullptr) throw std::runtime_error(std::string("no gait ") + name);
  return *g;
}

// Feet on the nominal rectangle, each stepping forward by v·cycle/… once per swing: the foot
// positions of every interval follow the feet that have landed.
struct Case {
  std::vector<ContactPhase> schedule;
  ComProblem problem;
};

Case makeCase(const char* gait_name, double vx, double horizon_cycles = 1.0, double phase = 0.0) {
  const Gait& g = gait(gait_name);
  Case c;
  c.schedule = contactSchedule(g, phase, horizon_cycles * g.cycle);
  const std::array<Eigen::Vector2d, kLegs> nominal{Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(0.3, -0.2),
                                                   Eigen::Vector2d(-0.3, 0.2), Eigen::Vector2d(-0.3, -0.2)};
  std::vector<std::array<Eigen::Vector2d, kLegs>> feet;
  std::array<Eigen::Vector2d, kLegs> now = nominal;
  ContactState prev{true, true, true, true};
  for (const ContactPhase& ph : c.schedule) {
    for (int leg = 0; leg < kLegs; ++leg)
      if (ph.stance[leg] && !prev[leg]) now[leg] = nominal[leg] + Eigen::Vector2d(vx * ph.start, 0);
    feet.push_back(now);
    prev = ph.stance;
  }
  setSegments(c.schedule, feet, 0.15, c.problem);
  c.problem.p0 = Eigen::Vector3d(0, 0, 0.45);
  c.problem.v0 = Eigen::Vector3d(vx, 0, 0);
  c.problem.path_start = Eigen::Vector2d::Zero();
  c.problem.v_ref = Eigen::Vector2d(vx, 0);
  return c;
}

ComPlan solve(const ComProblem& p, ComSolverKind kind, ComSolveInfo* info_out = nullptr,
              const ComOptions& options = {}) {
  ComMotionOptimizer opt(kind, options);
  ComPlan plan;
  const ComSolveInfo info = opt.solve(p, plan);
  EXPECT_TRUE(info.ok);
  if (info_out != nullptr) *info_out = info;
  return plan;
}

// The polygon in force at t (the segment containing t), or nullptr in flight.
const SupportPolygon* polygonAt(const ComProblem& p, const ComPlan& plan, double t) {
  for (std::size_t k = 0; k < plan.segments.size(); ++k)
    if (t >= plan.segments[k].start - 1e-12 && t <= plan.segments[k].start + plan.segments[k].duration + 1e-12)
      return &p.segments[k].polygon;
  return nullptr;
}

// Worst ZMP margin (m, positive inside) over dense times, skipping the first soft samples' span.
double worstZmpMargin(const ComProblem& p, const ComPlan& plan, double skip) {
  double worst = 1e9;
  for (const ComPlanSegment& s : plan.segments) {
    for (int i = 0; i <= 200; ++i) {
      const double t = s.start + s.duration * i / 200.0;
      if (t < skip) continue;
      const ComState st = plan.at(t);
      // Textbook form, independent of the constraint rows.
      const double denom = 9.81 + st.a.z();
      if (denom < 0.5) continue;  // at lift-off and touch-down the ZMP is undefined (free fall)
      const Eigen::Vector2d z(st.p.x() - st.p.z() * st.a.x() / denom, st.p.y() - st.p.z() * st.a.y() / denom);
      worst = std::min(worst, polygonAt(p, plan, t)->margin(z));
    }
  }
  return worst;
}

class EachSolver : public ::testing::TestWithParam<ComSolverKind> {};

TEST_P(EachSolver, StaticWalkKeepsTheZmpInsideTheTrianglesWithMargin) {
  Case c = makeCase("static_walk", 0.1);
  ComSolveInfo info;
  // SLSQP without the acceleration rows: with them it stops at its start on round-off here (two
  // evaluations, the ZMP 0.11 mm outside), where the SQP solves the same problem to within 10 µm.
  ComOptions options;
  if (GetParam() == ComSolverKind::kSlsqpNlopt) options.acceleration_continuity = AccelerationContinuity::kNone;
  const ComPlan plan = solve(c.problem, GetParam(), &info, options);
  // Triangles: the 2 cm margin minus what the sampling lets through between samples.
  EXPECT_GT(worstZmpMargin(c.problem, plan, 0.0), 0.01);
  EXPECT_LE(info.max_violation, 1e-4);  // c units: 10 µm of ZMP
  // The walk moves forward: the CoM ends ahead, near the regularizer's end.
  const double T = plan.duration();
  EXPECT_NEAR(plan.at(T).p.x(), 0.1 * T, 0.1);
}

TEST_P(EachSolver, TrotAndPaceKeepTheZmpWithinTheLineBand) {
  for (const char* name : {"trot", "pace", "walking_trot"}) {
    Case c = makeCase(name, 0.3);
    const ComPlan plan = solve(c.problem, GetParam());
    // The band is 1 mm wide: the ZMP stays within a few mm of the diagonal between samples.
    EXPECT_GT(worstZmpMargin(c.problem, plan, 0.0), -0.005) << name;
  }
}

TEST_P(EachSolver, InitialStateAndJunctionsAreContinuous) {
  for (const char* name : {"static_walk", "trot", "flying_trot", "bound", "pronk"}) {
    Case c = makeCase(name, 0.2, 1.5);
    const ComPlan plan = solve(c.problem, GetParam());
    ASSERT_EQ(plan.segments.size(), c.problem.segments.size());
    if (c.problem.segments.front().flight_before == 0) {
      EXPECT_LT((plan.at(0).p - c.problem.p0).norm(), 1e-8) << name;
      EXPECT_LT((plan.at(0).v - c.problem.v0).norm(), 1e-8) << name;
    }
    for (std::size_t k = 0; k + 1 < plan.segments.size(); ++k) {
      const ComPlanSegment &a = plan.segments[k], &b = plan.segments[k + 1];
      const double tf = b.start - (a.start + a.duration);
      const Eigen::Vector3d pa = a.alpha * eta(a.duration), va = a.alpha * etaDot(a.duration);
      const Eigen::Vector3d pb = b.alpha * eta(0), vb = b.alpha * etaDot(0);
      // Position and velocity continuous, through the ballistic flight where there is one.
      EXPECT_LT((pb - (pa + va * tf + 0.5 * kG * tf * tf)).norm(), 1e-6) << name << " junction " << k;
      EXPECT_LT((vb - (va + kG * tf)).norm(), 1e-6) << name << " junction " << k;
    }
  }
}

TEST_P(EachSolver, FlightPhasesMeetTheBallisticConditions) {
  // Two flying-trot cycles from phase 0.12: in flight now, three flights between segments, and
  // the horizon ends in the next one.
  Case c = makeCase("flying_trot", 0.5, 2.0, 0.12);
  ASSERT_TRUE(c.problem.ends_in_flight);
  int flights = 0;
  const ComPlan plan = solve(c.problem, GetParam());
  ASSERT_GT(c.problem.segments.front().flight_before, 0.0);
  {
    const double tl = plan.segments.front().start;
    const ComPlanSegment& s = plan.segments.front();
    EXPECT_LT((s.alpha * eta(0) - (c.problem.p0 + c.problem.v0 * tl + 0.5 * kG * tl * tl)).norm(), 1e-6);
    EXPECT_LT((s.alpha * etaDot(0) - (c.problem.v0 + kG * tl)).norm(), 1e-6);
    EXPECT_LT((s.alpha * etaDdot(0) - kG).norm(), 1e-6);
  }
  for (std::size_t k = 1; k < plan.segments.size(); ++k) {
    if (c.problem.segments[k].flight_before <= 0) continue;
    ++flights;
    const ComPlanSegment &a = plan.segments[k - 1], &b = plan.segments[k];
    // Free fall at lift-off and at touch-down: the stance legs carry no load there.
    EXPECT_LT((a.alpha * etaDdot(a.duration) - kG).norm(), 1e-6);
    EXPECT_LT((b.alpha * etaDdot(0) - kG).norm(), 1e-6);
    // In flight the plan is the parabola.
    const double tf = b.start - a.start - a.duration;
    EXPECT_NEAR(tf, c.problem.segments[k].flight_before, 1e-12);
    const ComState mid = plan.at(a.start + a.duration + 0.5 * tf);
    EXPECT_LT((mid.a - kG).norm(), 1e-12);
  }
  EXPECT_EQ(flights, 3);
  const ComPlanSegment& last = plan.segments.back();
  EXPECT_LT((last.alpha * etaDdot(last.duration) - kG).norm(), 1e-6) << "lift-off into the final flight";
}

TEST_P(EachSolver, AStateNoPlanCanRecoverUsesTheSlacksNotAnException) {
  // Measured accelerating sideways at 8 m/s² on a trot line: the ZMP is 37 cm off the line now,
  // and only the softened first samples let the plan start from there.
  Case c = makeCase("trot", 0.2);
  c.problem.use_initial_acceleration = true;
  c.problem.a0 = Eigen::Vector3d(0.0, 8.0, 0.0);
  ComSolveInfo info;
  ComMotionOptimizer opt(GetParam());
  ComPlan plan;
  ASSERT_NO_THROW(info = opt.solve(c.problem, plan));
  ASSERT_TRUE(info.ok);
  EXPECT_GT(info.soft_used, 1e-3);
  for (double t = 0; t < plan.duration(); t += 0.01) ASSERT_TRUE(plan.at(t).p.allFinite());
  // The initial state is honoured all the same.
  EXPECT_LT((plan.at(0).v - c.problem.v0).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(ComMotion, EachSolver,
                         ::testing::Values(ComSolverKind::kSqpChain, ComSolverKind::kSqpEiquadprog,
                                           ComSolverKind::kSlsqpNlopt),
                         [](const auto& param_info) {
                           switch (param_info.param) {
                             case ComSolverKind::kSqpChain: return "sqp_chain";
                             case ComSolverKind::kSqpEiquadprog: return "sqp_dense";
                             default: return "slsqp";
                           }
                         });

// The ZMP rows' gradients in the solvers' variables (chain rule through the basis, the time
// scaling and the equality elimination) against central differences, on every gait.
TEST(ComMotion, ZmpRowGradientsMatchFiniteDifferences) {
  for (const char* name : {"static_walk", "trot", "flying_trot", "bound", "pronk"}) {
    for (const Eigen::Vector2d& gradient : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.3, -0.2)}) {
      Case c = makeCase(name, 0.3);
      c.problem.ground_gradient = gradient;
      ComMotionOptimizer opt;
      EXPECT_LT(opt.zmpGradientError(c.problem), 1e-6) << name << " on ground rising " << gradient.transpose();
    }
  }
}

// On a slope the ZMP rows stand on the ground: where the line of the gravito-inertial force
// through the CoM meets the plane (solved here as a line and a plane, independent of the rows'
// algebra) lies inside each support polygon's projection. The 20° slope rises along x and the
// trot's CoM moves along it: rows about e_z at the start's height put this ZMP 7.5 mm outside
// the trot's line band.
TEST_P(EachSolver, OnASlopeTheZmpOnTheGroundStaysInside) {
  const Eigen::Vector2d gradient(std::tan(20.0 * M_PI / 180.0), 0.05);
  for (const char* name : {"static_walk", "trot"}) {
    SCOPED_TRACE(name);
    Case c = makeCase(name, name[0] == 's' ? 0.1 : 0.5);
    c.problem.ground_gradient = gradient;
    c.problem.ground_height = 0.02;
    c.problem.p0.z() = 0.02 + 0.45;
    ComOptions options;
    if (GetParam() == ComSolverKind::kSlsqpNlopt) options.acceleration_continuity = AccelerationContinuity::kNone;
    const ComPlan plan = solve(c.problem, GetParam(), nullptr, options);
    const Eigen::Vector3d n = Eigen::Vector3d(-gradient.x(), -gradient.y(), 1.0).normalized();
    const Eigen::Vector3d o(0.0, 0.0, 0.02);  // on the ground: the path starts at xy = 0
    double worst = 1e9, worst_level = 1e9;
    for (const ComPlanSegment& sg : plan.segments) {
      for (int i = 0; i <= 100; ++i) {
        const double t = sg.start + sg.duration * i / 100.0;
        const ComState st = plan.at(t);
        const Eigen::Vector3d d = kG - st.a;  // along the gravito-inertial force
        if (n.dot(-d) < 0.5) continue;
        const Eigen::Vector3d z = st.p + d * (n.dot(o - st.p) / n.dot(d));
        worst = std::min(worst, polygonAt(c.problem, plan, t)->margin(z.head<2>()));
        const Eigen::Vector3d z_level = st.p + d * ((o.z() - st.p.z()) / d.z());
        worst_level = std::min(worst_level, polygonAt(c.problem, plan, t)->margin(z_level.head<2>()));
      }
    }
    EXPECT_GT(worst, name[0] == 's' ? 0.01 : -0.005);
    RecordProperty(std::string(name) + "_level_plane_margin_mm", std::to_string(1e3 * worst_level));
    // The CoM climbs with the ground under it: the regularizer's height follows the slope.
    const double T = plan.duration();
    const ComState end = plan.at(T);
    EXPECT_NEAR(end.p.z() - (0.02 + gradient.dot(end.p.head<2>())), 0.45, 0.03);
  }
}

TEST(ComMotion, TheDenseSqpAndSlsqpFindTheSamePlan) {
  for (const char* name : {"static_walk", "trot", "flying_trot"}) {
    Case c = makeCase(name, 0.3);
    // Both run to convergence, past the real-time defaults.
    ComOptions tight;
    tight.zmp_tolerance = 1e-8;
    tight.max_iterations = 30;
    ComSolveInfo a, b;
    const ComPlan pa = solve(c.problem, ComSolverKind::kSqpEiquadprog, &a, tight);
    const ComPlan pb = solve(c.problem, ComSolverKind::kSlsqpNlopt, &b, tight);
    EXPECT_NEAR(a.cost, b.cost, 1e-4 * (1 + std::abs(a.cost))) << name;
    double d = 0;
    for (double t = 0; t < pa.duration(); t += 0.005) d = std::max(d, (pa.at(t).p - pb.at(t).p).norm());
    EXPECT_LT(d, 1e-3) << name;
  }
}

// The SQP in knot states (a chain QP per iteration) and the SQP on the coefficients (equalities
// eliminated, dense QPs) solve one problem: the same plan on every gait, from starts in stance
// and in flight, on a slope, with each continuity option and a given initial acceleration, cold
// and warm-started as the planner re-plans.
TEST(ComMotion, TheChainSqpFindsTheDenseSqpsPlan) {
  struct Variant {
    const char* gait;
    double vx, phase;
    AccelerationContinuity acc = AccelerationContinuity::kWithinSupport;
    bool slope = false, a0 = false;
  };
  const std::vector<Variant> variants{
      {"static_walk", 0.1, 0.0},
      {"trot", 0.5, 0.0},
      {"trot", 0.5, 0.3, AccelerationContinuity::kNone},
      {"trot", 0.3, 0.6, AccelerationContinuity::kEverywhere, true},
      {"walking_trot", 0.4, 0.1, AccelerationContinuity::kWithinSupport, false, true},
      {"pace", 0.3, 0.2},
      {"flying_trot", 0.8, 0.0},
      {"flying_trot", 0.8, 0.45},  // starts in flight
      {"bound", 0.6, 0.2},
      {"pronk", 0.3, 0.0, AccelerationContinuity::kWithinSupport, true},
  };
  ComOptions tight;
  tight.zmp_tolerance = 1e-9;
  tight.max_iterations = 40;
  int flights = 0;
  for (const Variant& v : variants) {
    SCOPED_TRACE(std::string(v.gait) + " at phase " + std::to_string(v.phase));
    Case c = makeCase(v.gait, v.vx, 1.0, v.phase);
    if (c.problem.segments.front().flight_before > 0) ++flights;
    if (v.slope) c.problem.ground_gradient = Eigen::Vector2d(0.18, -0.05);
    if (v.a0) {
      c.problem.use_initial_acceleration = true;
      c.problem.a0 = Eigen::Vector3d(0.4, -0.2, 0.3);
    }
    ComOptions o = tight;
    o.acceleration_continuity = v.acc;
    ComSolveInfo ic, id;
    const ComPlan chain = solve(c.problem, ComSolverKind::kSqpChain, &ic, o);
    const ComPlan dense = solve(c.problem, ComSolverKind::kSqpEiquadprog, &id, o);
    EXPECT_NEAR(ic.cost, id.cost, 1e-6 * (1 + std::abs(id.cost)));
    // The interior point meets the rows to 1e-9; eiquadprog's active set leaves up to 1e-5 (c
    // units: 1 µm of ZMP) and buys cost with it, which is most of the difference below.
    EXPECT_LE(ic.max_violation, std::max(id.max_violation, 0.0) + 1e-8);
    ASSERT_EQ(chain.segments.size(), dense.segments.size());
    double dp = 0, dv = 0;
    for (double t = 0; t < dense.duration(); t += 0.002) {
      dp = std::max(dp, (chain.at(t).p - dense.at(t).p).norm());
      dv = std::max(dv, (chain.at(t).v - dense.at(t).v).norm());
    }
    EXPECT_LT(dp, 5e-5);
    EXPECT_LT(dv, 1e-3);
    // Re-planned 50 ms on, warm-started from the plan in force, with the real-time defaults.
    Case next = makeCase(v.gait, v.vx, 1.0, v.phase + 0.05 / gait(v.gait).cycle);
    next.problem.ground_gradient = c.problem.ground_gradient;
    next.problem.p0 = dense.at(0.05).p;
    next.problem.v0 = dense.at(0.05).v;
    ComOptions rt;
    rt.acceleration_continuity = v.acc;
    ComMotionOptimizer oc(ComSolverKind::kSqpChain, rt), od(ComSolverKind::kSqpEiquadprog, rt);
    ComPlan wc, wd;
    ASSERT_TRUE(oc.solve(next.problem, wc, &chain, 0.05).ok);
    ASSERT_TRUE(od.solve(next.problem, wd, &dense, 0.05).ok);
    dp = 0;
    for (double t = 0; t < wd.duration(); t += 0.002) dp = std::max(dp, (wc.at(t).p - wd.at(t).p).norm());
    EXPECT_LT(dp, 1e-4);  // both stop within zmp_tolerance of the rows: 0.1 mm of ZMP
  }
  EXPECT_GE(flights, 1);
}

TEST(ComMotion, AWarmStartFromThePlanInForceConvergesToTheSamePlan) {
  Case c = makeCase("trot", 0.4, 1.0);
  ComMotionOptimizer opt;
  ComPlan cold, warm;
  const ComSolveInfo ic = opt.solve(c.problem, cold);
  const ComSolveInfo iw = opt.solve(c.problem, warm, &cold, 0.0);
  ASSERT_TRUE(ic.ok && iw.ok);
  EXPECT_LE(iw.iterations, ic.iterations);
  // Both stop once the linearized ZMP rows are within zmp_tolerance (0.1 mm of ZMP).
  for (double t = 0; t < cold.duration(); t += 0.01) EXPECT_LT((cold.at(t).p - warm.at(t).p).norm(), 1e-4);
}

// By default (kWithinSupport) the acceleration is continuous within one stance interval (the
// pieces setSegments cuts it into); where the support changes it may jump. Without the rows the pieces'
// junctions jump too, which is what the WBC's feed-forward and contact forces follow.
TEST(ComMotion, AccelerationIsContinuousWithinASupportAndMayJumpWhereItChanges) {
  for (const char* name : {"trot", "walking_trot", "static_walk"}) {
    Case c = makeCase(name, 0.4, 2.0);
    ComOptions none;
    none.acceleration_continuity = AccelerationContinuity::kNone;
    const ComPlan free = solve(c.problem, ComSolverKind::kSqpEiquadprog, nullptr, none);
    const ComPlan plan = solve(c.problem, ComSolverKind::kSqpEiquadprog, nullptr, ComOptions{});
    int within = 0;
    double free_jump = 0.0, change_jump = 0.0;
    for (std::size_t k = 0; k + 1 < plan.segments.size(); ++k) {
      const ComPlanSegment &a = plan.segments[k], &b = plan.segments[k + 1];
      const Eigen::Vector3d jump = b.alpha * etaDdot(0.0) - a.alpha * etaDdot(a.duration);
      const ComPlanSegment &fa = free.segments[k], &fb = free.segments[k + 1];
      const double fj = (fb.alpha * etaDdot(0.0) - fa.alpha * etaDdot(fa.duration)).norm();
      if (c.problem.segments[k + 1].same_support) {
        ++within;
        EXPECT_LT(jump.norm(), 1e-6) << name << " junction " << k;
        free_jump = std::max(free_jump, fj);
      } else {
        change_jump = std::max(change_jump, jump.norm());
      }
    }
    EXPECT_GT(within, 0) << name;
    EXPECT_GT(free_jump, 0.01) << name << ": without the rows the pieces' junctions jump (m/s²)";
    EXPECT_GT(change_jump, 0.05) << name << ": where the support changes the ZMP moves, and p̈ with it";
    EXPECT_GT(worstZmpMargin(c.problem, plan, 0.05), -0.005) << name;
  }
}

TEST(ComMotion, TheRegularizerIsThePathOfTheCommandFromItsStart) {
  ComProblem p;
  ComSegmentSpec s;
  s.duration = 0.5;
  p.segments = {s, s};
  p.path_start = Eigen::Vector2d(0.1, -0.2);
  p.v_ref = Eigen::Vector2d(0.5, 0.1);
  p.yaw_rate = 0.4;
  p.height = 0.4;
  p.ground_height = 0.05;
  const double tau = 1.0, h = 1e-6;
  const Eigen::Vector3d start = ComMotionOptimizer::regularizer(p, 0.0);
  EXPECT_LT((start.head<2>() - p.path_start).norm(), 1e-12);
  EXPECT_NEAR(start.z(), 0.45, 1e-12);
  // Everywhere on it the velocity is the command turned by ω t, and its position the integral of
  // that (the trapezoid rule on 20 000 steps, independent of the closed form).
  Eigen::Vector2d x = p.path_start;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double t0 = tau * i / n, t1 = tau * (i + 1) / n;
    x += 0.5 * (t1 - t0) *
         (Eigen::Rotation2Dd(p.yaw_rate * t0) * p.v_ref + Eigen::Rotation2Dd(p.yaw_rate * t1) * p.v_ref);
    if ((i + 1) % 5000 == 0) {
      const Eigen::Vector3d r = ComMotionOptimizer::regularizer(p, t1);
      EXPECT_LT((r.head<2>() - x).norm(), 1e-9) << t1;
      const Eigen::Vector2d v = (r - ComMotionOptimizer::regularizer(p, t1 - h)).head<2>() / h;
      EXPECT_LT((v - Eigen::Rotation2Dd(p.yaw_rate * t1) * p.v_ref).norm(), 1e-5) << t1;
    }
  }
  // After the horizon it stays at its end.
  EXPECT_LT((ComMotionOptimizer::regularizer(p, 1.5) - ComMotionOptimizer::regularizer(p, tau)).norm(), 1e-15);
}

TEST(ComMotion, IntervalsOfAFewMillisecondsJoinANeighbour) {
  const std::array<Eigen::Vector2d, kLegs> f{Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(0.3, -0.2),
                                             Eigen::Vector2d(-0.3, 0.2), Eigen::Vector2d(-0.3, -0.2)};
  const ContactState all{true, true, true, true}, diag{true, false, false, true}, none{};
  auto segments = [&](const std::vector<ContactPhase>& schedule) {
    ComProblem p;
    const std::vector<std::array<Eigen::Vector2d, kLegs>> feet(schedule.size(), f);
    setSegments(schedule, feet, 1.0, p);
    return p;
  };
  auto total = [](const ComProblem& p) {
    double t = 0;
    for (const ComSegmentSpec& s : p.segments) t += s.duration + s.flight_before;
    return t;
  };
  // First 2 ms and last 1 ms: three intervals, one segment each for the long ones.
  ComProblem p = segments({{0.0, 0.002, all}, {0.002, 0.2, diag}, {0.2, 0.499, all}, {0.499, 0.5, diag}});
  ASSERT_EQ(p.segments.size(), 2u);
  EXPECT_NEAR(p.segments[0].duration, 0.2, 1e-12);
  EXPECT_FALSE(p.segments[0].polygon.contains(f[1]));  // the diagonal's line, not the four feet
  EXPECT_NEAR(p.segments[1].duration, 0.3, 1e-12);
  EXPECT_TRUE(p.segments[1].polygon.contains(f[1], -1e-9));
  EXPECT_NEAR(total(p), 0.5, 1e-12);
  // At 10 ms and over, each keeps its own.
  EXPECT_EQ(segments({{0.0, 0.011, all}, {0.011, 0.2, diag}, {0.2, 0.211, all}}).segments.size(), 3u);
  // Not across a flight: a 2 ms stance after one keeps its ballistic ties.
  p = segments({{0.0, 0.2, diag}, {0.2, 0.3, none}, {0.3, 0.302, diag}, {0.302, 0.5, all}});
  ASSERT_EQ(p.segments.size(), 3u);
  EXPECT_NEAR(p.segments[1].flight_before, 0.1, 1e-12);
  EXPECT_NEAR(p.segments[1].duration, 0.002, 1e-12);
  EXPECT_NEAR(total(p), 0.5, 1e-12);
  // A lone short interval stays: there is nothing to join.
  EXPECT_EQ(segments({{0.0, 0.003, all}}).segments.size(), 1u);
}

TEST(ComMotion, BadProblemsAreRefusedNotSolved) {
  Case c = makeCase("trot", 0.2);
  ComMotionOptimizer opt;
  ComPlan plan;
  ComProblem p = c.problem;
  p.v0.x() = std::nan("");
  EXPECT_FALSE(opt.solve(p, plan).ok);
  p = c.problem;
  p.segments.clear();
  EXPECT_FALSE(opt.solve(p, plan).ok);
  p = c.problem;
  p.segments[0].duration = 0.0;
  EXPECT_FALSE(opt.solve(p, plan).ok);
  EXPECT_THROW(comSolverKind("ipopt"), InputError);
}

}  // namespace
}  // namespace pronk::planning
