// A Plan as the PRONK_PLAN telemetry message (firmware_if/lcm/plan_t.lcm). Runs in the planner
// thread or a tool, never in the control loop: it allocates.
#pragma once

#include "core/planning/planner.hpp"
#include "pronk_lcm/plan_t.hpp"

namespace pronk::planning {

// The CoM plan sampled every `dt` seconds; the estimate the plan started from.
pronk_lcm::plan_t planMessage(const Plan& plan, const PlannerInput& from, double dt = 0.01);

}  // namespace pronk::planning
