// How the control loop reaches the planner: it hands over its state and command (submit) and
// takes the newest good plan (latest), never waiting. PlannerThread is the real one; a test can
// stand in a fake that serves plans it made itself.
#pragma once

#include "core/planning/planner.hpp"

namespace pronk::planning {

class PlanSource {
 public:
  virtual ~PlanSource() = default;
  virtual void submit(const PlannerInput& input) = 0;
  virtual const Plan* latest() = 0;  // nullptr before the first
};

}  // namespace pronk::planning
