// pronk-bringup: commissioning a robot on its CAN buses, one verb at a time, each safe on a
// powered robot. `scan` probes every node id with the exit-motor-mode frame (no driver moves
// for it, and each it reaches is left out of motor mode) and compares the answers with the
// config's motor map; `check` reads every configured joint the same way and holds it against the
// config's joint limits.
#include "tools/cli.hpp"

#include <cstdio>

#include "core/bringup/check.hpp"
#include "core/bringup/scan.hpp"
#include "core/common/error.hpp"
#include "core/model/robot_config.hpp"
#include "firmware_if/bus_factory.hpp"

int main(int argc, char** argv) {
  using namespace pronk;
  CLI::App app{"Bring-up of a robot on its CAN buses: what answers, and is it what the config says."};
  app.footer(R"(
Every verb is safe on a powered robot: `scan` and `check` send only exit-motor-mode frames, which
every MIT-mode firmware answers with its state and none moves for.
Exit codes: 0 as the config says, 1 findings (listed, each with what to do), 2 bad arguments,
configuration or a bus that cannot be opened.)");
  app.require_subcommand(1);
  std::string robot_path, bus = "can0";
  app.add_option("robot", robot_path, "robot config, e.g. config/robots/a30.yaml")->required();
  app.add_option("--bus", bus, "first bus: can0, vcan0, udp, udp:GROUP:PORT (bus k is the k-th from it)")
      ->capture_default_str();
  bringup::ScanOptions scan_options;
  CLI::App* scan = app.add_subcommand("scan", "which node ids answer on each bus, against the config's motor map");
  scan->add_option("--first-id", scan_options.first_id, "first node id probed")->capture_default_str();
  scan->add_option("--last-id", scan_options.last_id, "last node id probed")->capture_default_str();
  scan->add_option("--window", scan_options.window_s, "s to await each probe's replies")->capture_default_str();
  CLI::App* check = app.add_subcommand("check", "every joint's reading against the config's joint limits");
  check->add_option("--window", scan_options.window_s, "s to await each probe's replies")->capture_default_str();
  PRONK_CLI_PARSE(app, argc, argv);
  try {
    const auto& o = scan_options;
    if (!(o.first_id >= 1 && o.first_id <= o.last_id && o.last_id <= 127)) {
      throw InputError("--first-id/--last-id", "must be 1 <= first <= last <= 127");
    }
    if (!(o.window_s >= 0.001 && o.window_s <= 1.0)) throw InputError("--window", "must be 0.001..1 s");
    const model::Robot robot = model::loadRobot(robot_path);
    const bringup::BusOpener open = [&](int b) { return can::openBus(can::busSpec(bus, b)); };
    if (scan->parsed()) {
      const bringup::ScanReport report = bringup::scan(robot, open, o);
      std::fputs(bringup::formatScan(robot, report).c_str(), stdout);
      return report.asConfigured() ? 0 : 1;
    }
    if (check->parsed()) {
      const bringup::CheckReport report = bringup::check(robot, open, o.window_s);
      std::fputs(bringup::formatCheck(robot, report).c_str(), stdout);
      return report.ok() ? 0 : 1;
    }
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pronk-bringup: %s\n", e.what());
    return 2;
  }
}
