// One joint's command for a period, joint side (model order, before the motor map): the
// impedance law every MIT-mode driver runs, τ = kp (q_des − q) + kd (q̇_des − q̇) + τ_ff. The WBC
// produces them, the modes write them, the hardware interface encodes them.
#pragma once

namespace pronk {

struct JointCommand {
  double q_des = 0.0, qd_des = 0.0, tau_ff = 0.0, kp = 0.0, kd = 0.0;
};

}  // namespace pronk
