// pronk-plan: runs the planner offline, re-planning every --replan seconds along its own plan
// (a robot that tracks perfectly), and writes every plan to an LCM log as PRONK_PLAN, for
// tools/plot-plan and lcm-logplayer. For tuning gaits and weights away from a robot.
#include <lcm/lcm-cpp.hpp>
#include "tools/cli.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/common/error.hpp"
#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"
#include "core/planning/plan_telemetry.hpp"

int main(int argc, char** argv) {
  using namespace pronk;
  using namespace pronk::planning;
  CLI::App app{"Plans a gait offline and logs every re-plan (PRONK_PLAN) to an LCM log file."};
  std::string robot_path, gaits_path, gait_name = "trot", then_name, solver = "sqp", log_path;
  double vx = 0.3, vy = 0.0, yaw_rate = 0.0, duration = 2.0, replan = 0.05, switch_at = 1.0;
  app.add_option("robot", robot_path, "robot config, e.g. config/robots/a30.yaml")->required();
  app.add_option("--gaits", gaits_path, "gait library (config/gaits.yaml)")->required();
  app.add_option("--gait", gait_name, "gait to run")->capture_default_str();
  app.add_option("--then", then_name, "gait to switch to (at the first cycle end after --switch-at)");
  app.add_option("--switch-at", switch_at, "s")->capture_default_str();
  app.add_option("--vx", vx, "reference velocity, heading frame, m/s")->capture_default_str();
  app.add_option("--vy", vy, "m/s")->capture_default_str();
  app.add_option("--yaw-rate", yaw_rate, "rad/s")->capture_default_str();
  app.add_option("--duration", duration, "s of plan time")->capture_default_str();
  app.add_option("--replan", replan, "re-plan interval τ, s")->capture_default_str();
  app.add_option("--solver", solver, "CoM solver: sqp (knot states, chain QP), sqp-dense (the reference) or slsqp")->capture_default_str();
  app.add_option("--log", log_path, "LCM log file to write")->required();
  PRONK_CLI_PARSE(app, argc, argv);
  try {
    if (!(replan > 0.001 && replan < 1.0)) throw InputError("--replan", "must be in (0.001, 1) s");
    if (!(duration > 0 && duration < 600)) throw InputError("--duration", "must be in (0, 600) s");
    const model::Robot robot = model::loadRobot(robot_path);
    const GaitLibrary lib = loadGaits(gaits_path, robot.config);
    const Gait* gait = lib.find(gait_name);
    if (gait == nullptr) throw InputError(gaits_path, "no gait '" + gait_name + "'");
    const Gait* then = then_name.empty() ? nullptr : lib.find(then_name);
    if (!then_name.empty() && then == nullptr) throw InputError(gaits_path, "no gait '" + then_name + "'");
    PlannerConfig cfg;
    cfg.solver = comSolverKind(solver);
    Planner planner(robot, cfg);

    PlannerInput in = standingInput(robot, *gait);
    in.v_ref = Eigen::Vector2d(vx, vy);
    in.yaw_rate = yaw_rate;
    lcm::LogFile log(log_path, "w");
    if (!log.good()) throw InputError(log_path, "cannot write the log");
    Plan plans[2];
    const Plan* prev = nullptr;
    int cur = 0, failed = 0, n = 0;
    std::vector<double> ms;
    for (double t = 0; t < duration; t += replan, ++n) {
      if (then != nullptr && t >= switch_at && in.gait != then) in.next = then;
      Plan& out = plans[cur];
      planner.plan(in, prev, out);
      if (!out.valid) {
        ++failed;
        if (prev == nullptr) throw InputError("planner", "the first plan failed");
      } else {
        prev = &out;
        cur = 1 - cur;
      }
      ms.push_back(out.solve_seconds * 1e3);
      const pronk_lcm::plan_t msg = planMessage(*prev, in);
      std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
      msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
      lcm::LogEvent ev{};
      ev.eventnum = n;
      ev.timestamp = msg.utime;
      ev.channel = "PRONK_PLAN";
      ev.datalen = static_cast<int32_t>(buf.size());
      ev.data = buf.data();
      log.writeEvent(&ev);
      const PlannerInput following = advanceAlongPlan(*prev, in, replan);
      in = following;
    }
    std::sort(ms.begin(), ms.end());
    std::printf("pronk-plan: %d re-plans, %d failed, solve median %.2f ms, max %.2f ms -> %s\n", n, failed,
                ms[ms.size() / 2], ms.back(), log_path.c_str());
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-plan: %s\n", e.what());
    return 2;
  }
}
