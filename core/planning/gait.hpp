// Gaits as data and the contact schedule they give over a horizon (docs/method.md §2). A gait is a
// cycle duration and, per leg, the cycle phases of lift-off and touch-down; static walk, trots,
// pace, bound and pronk are parameter sets in config/gaits.yaml, not code.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/model/robot_config.hpp"

namespace pronk::planning {

using model::kLegs;
using ContactState = std::array<bool, kLegs>;

struct Gait {
  std::string name;
  double cycle = 1.0;                      // s
  std::array<bool, kLegs> swings{};        // legs that ever leave the ground
  std::array<double, kLegs> lift_off{};    // phase in [0, 1)
  std::array<double, kLegs> touch_down{};  // phase in [0, 1)
  // Default footholds at this fraction of the feet's nominal fore-aft distance from the CoM. A
  // pair alone carries a bound: from under the hips, holding the base level would take more
  // friction than the feet have (d / h = 0.67-0.88 on the a30), so its feet land inward.
  double stance_length = 1.0;
  // The default foothold is the hip this fraction f of the stance after touch-down: steady walking
  // puts the stance (1 − 2 f) 3 T v / 8 behind the hips (T the stance, v the speed), centred at ½
  // (docs/method.md §4).
  double foothold_phase = 0.25;
  // The swings' apex, of the robot's swing height. A bound's pair lifts together in 0.2 s (32 h / T²
  // at lift-off): at the a30's 0.1 m its bound fell in 2 of 7 runs, at 0.08 in none.
  double swing_height = 1.0;
  // The library's full_stance_min: the shortest all-feet-down pause of a change to or from it, s.
  double full_stance_min = 0.15;

  bool inStance(int leg, double phase) const;  // phase taken modulo 1
  ContactState contacts(double phase) const;
  // Duration of the longest all-feet-down phase in one cycle, s.
  double fullStance() const;
};

struct GaitLibrary {
  std::vector<Gait> gaits;
  double full_stance_min = 0.15;
  const Gait* find(const std::string& name) const;
};

// A gait names its legs by role (model::kRoleNames), so one file serves robots whatever their
// makers call the legs; per-leg arrays are in role order, like the robot config's legs.
GaitLibrary loadGaits(const std::string& path);
// The library for one robot: its gait_cycles in place of the file's cycles.
// A gait_cycles entry that names no gait of the file is an InputError naming the robot config.
GaitLibrary loadGaits(const std::string& path, const model::RobotConfig& robot);

// An interval of constant contacts, in time from now.
struct ContactPhase {
  double start = 0.0;
  double end = 0.0;
  ContactState stance{};
};

// The contact schedule over [0, horizon) running `gait` from `phase` (its position in the cycle).
// With `next` given, the current gait finishes its cycle, all feet stay down for transitionPause, then `next` starts at
// phase 0. Intervals shorter than `min_duration` are merged into their neighbours.
// Length of the all-feet-down phase between `from` and `to`: the longer of their full-stance
// phases, and at least their library's full_stance_min.
double transitionPause(const Gait& from, const Gait& to);

std::vector<ContactPhase> contactSchedule(const Gait& gait, double phase, double horizon, const Gait* next = nullptr,
                                          double min_duration = 0.05);

}  // namespace pronk::planning
