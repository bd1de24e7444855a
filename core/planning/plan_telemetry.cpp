#include "core/planning/plan_telemetry.hpp"

#include <cmath>

#include "core/planning/com_spline.hpp"

namespace pronk::planning {

namespace {
constexpr int kSwingSamples = 10;  // plan_t.swing_path's second dimension
}  // namespace

pronk_lcm::plan_t planMessage(const Plan& plan, const PlannerInput& from, double dt) {
  pronk_lcm::plan_t m{};
  m.utime = static_cast<int64_t>(std::llround(plan.t0 * 1e6));
  m.solve_ms = plan.solve_seconds * 1e3;
  m.ok = plan.valid;
  m.solver_iterations = plan.info.iterations;
  m.max_violation = plan.info.max_violation;
  m.soft_used = plan.info.soft_used;
  m.overshoot = plan.info.overshoot;
  for (int i = 0; i < 3; ++i) {
    m.com_estimate[i] = from.p_com[i];
    m.com_velocity_estimate[i] = from.v_com[i];
  }
  // The ZMP on the ground as the plan's ZMP rows have it: through the terrain under the CoM at
  // the start, about the plan's ground normal.
  const Eigen::Vector3d o(from.p_com.x(), from.p_com.y(), plan.terrain.heightAt(from.p_com.head<2>()));
  const Eigen::Vector3d n_W = plan.groundNormal();
  const int n = plan.duration() > 0 ? static_cast<int>(std::floor(plan.duration() / dt)) + 1 : 0;
  m.num_samples = n;
  m.t.resize(n);
  m.com.assign(n, std::vector<double>(3));
  m.zmp.assign(n, std::vector<double>(2));
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const ComState s = plan.com.at(t);
    m.t[k] = t;
    for (int i = 0; i < 3; ++i) m.com[k][i] = s.p[i];
    // In flight (or at free fall) the ZMP is undefined: NaN, which plots leave out.
    const bool defined = n_W.dot(s.a - plan.com.g) > 0.5 &&
                         plan.inStance(0, t) + plan.inStance(1, t) + plan.inStance(2, t) + plan.inStance(3, t) > 0;
    const Eigen::Vector3d z = o + zmp(s.p - o, s.a, n_W, plan.com.g);
    m.zmp[k][0] = defined ? z.x() : std::nan("");
    m.zmp[k][1] = defined ? z.y() : std::nan("");
  }
  m.num_phases = static_cast<int32_t>(plan.schedule.size());
  for (std::size_t i = 0; i < plan.schedule.size(); ++i) {
    const ContactPhase& p = plan.schedule[i];
    m.phase_start.push_back(p.start);
    m.phase_end.push_back(p.end);
    int8_t bits = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      if (p.stance[leg]) bits = static_cast<int8_t>(bits | (1 << leg));
    m.phase_stance.push_back(bits);
    for (const Eigen::Vector2d& v : plan.polygons[i].vertices) {
      m.vertex_phase.push_back(static_cast<int32_t>(i));
      m.vertex.push_back({v.x(), v.y()});
    }
  }
  m.num_vertices = static_cast<int32_t>(m.vertex.size());
  for (int leg = 0; leg < kLegs; ++leg) {
    m.leg_swings[leg] = plan.legs[leg].swings;
    const Eigen::Vector3d f = plan.legs[leg].swings ? plan.legs[leg].foothold : from.feet[leg];
    for (int i = 0; i < 3; ++i) m.foothold[leg][i] = f[i];
    m.touch_down[leg] = plan.legs[leg].swings ? plan.legs[leg].swing.t_touch : 0.0;
    // The swing's path, lift-off to touch-down (a leg that stays down: its foot, repeated).
    const SwingSpec& sw = plan.legs[leg].swing;
    for (int k = 0; k < kSwingSamples; ++k) {
      const double t = sw.t_lift + (sw.t_touch - sw.t_lift) * k / (kSwingSamples - 1);
      const Eigen::Vector3d p = plan.legs[leg].swings ? swingState(sw, t).p : from.feet[leg];
      for (int i = 0; i < 3; ++i) m.swing_path[leg][k][i] = p[i];
    }
  }
  return m;
}

}  // namespace pronk::planning
