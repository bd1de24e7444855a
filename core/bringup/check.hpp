// Bring-up's position check: every joint's reading (through the config's motor map) against its
// range. The readings come from a scan of the configured ids, so the check moves nothing and
// leaves each driver out of motor mode.
//
// Two ranges: the URDF's, the mechanical stops, which no joint can read beyond when its driver is
// set up right; and the config's tighter ones, the controller's, which a robot resting on its
// stops (lying folded, say) may be beyond. A reading beyond the stops is a driver set up wrongly:
// a zero offset off, a reversed direction (a one-sided knee range then reads on the wrong side),
// or a position read whole rotor turns off (a single-turn rotor encoder behind the gearbox: one
// turn is 2π / (gearbox · r) at the joint). The check says which of these would explain it.
#pragma once

#include <string>
#include <vector>

#include "core/bringup/scan.hpp"

namespace pronk::bringup {

struct JointCheck {
  enum class Status {
    kOk,
    kNearLimit,     // within kNearLimit of a controller's limit
    kBeyondLimits,  // beyond the controller's limits, inside the stops: resting on a stop?
    kOutside,       // beyond the stops: set up wrongly
    kNoAnswer,
    kAmbiguous  // more than one driver answers the id
  };
  Status status = Status::kNoAnswer;
  double q = 0.0;                   // the reading (rad), when there is one
  double q_min = 0.0, q_max = 0.0;  // the config's (controller's) limits
  double stop_min = 0.0, stop_max = 0.0;  // the URDF's
  double turn = 0.0;                // one rotor turn at the joint, rad
  // kOutside, what would explain it: −q inside the stops (a reversed direction); the fewest whole
  // rotor turns (more than half a turn off) that bring it inside (0: none).
  bool reversed_fits = false;
  int turns = 0;
};

struct CheckReport {
  std::vector<JointCheck> joints;  // q_j order
  bool ok() const;                 // every joint answered once and reads inside its stops
};

// Near a limit: within this of it.
inline constexpr double kNearLimit = 0.05;  // rad
// How far a joint pressed on a stop may read beyond it (the stop's give, the encoder's resolution).
inline constexpr double kStopTolerance = 0.02;  // rad

// A reading inside a joint's stops (the URDF's limits), with kStopTolerance of give.
inline bool insideStops(const model::JointLimits& stops, double q) {
  return q >= stops.q_min - kStopTolerance && q <= stops.q_max + kStopTolerance;
}

// Scans the ids the config lists and checks each joint's reading.
CheckReport check(const model::Robot& robot, const BusOpener& open, double window_s = 0.01);
// The check of readings already scanned.
CheckReport checkReadings(const model::Robot& robot, const ScanReport& scan);

std::string formatCheck(const model::Robot& robot, const CheckReport& report);

}  // namespace pronk::bringup
