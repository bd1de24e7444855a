# Mini-Cheetah-class quadruped, about 9 kg, 17/17/26 N·m joints (figures in tools/gen-quadruped-urdf).
# Schema: config/robots/README.md
name: pronk-m9
urdf: m9.urdf

# Each leg's role is what the gaits call it. Legs in role order, and within each leg the joint
# order (hip to foot), define q_j.
legs:
  - {name: LF, role: front_left, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, role: front_right, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
  - {name: LH, role: hind_left, joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_FOOT}
  - {name: RH, role: hind_right, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}

nominal_stance:
  base_height: 0.301
  joint_positions:
    LF: [0.0, 0.8, -1.6]
    RF: [0.0, 0.8, -1.6]
    LH: [0.0, 0.8, -1.6]
    RH: [0.0, 0.8, -1.6]

# The controller's limits: inside the URDF's hard limits.
joint_limits:
  LF_HAA: {position: [-0.9, 0.9], velocity: 40.0, effort: 17.0}
  LF_HFE: {position: [-2.7, 2.7], velocity: 40.0, effort: 17.0}
  LF_KFE: {position: [-2.6, -0.05], velocity: 25.8, effort: 26.0}
  RF_HAA: {position: [-0.9, 0.9], velocity: 40.0, effort: 17.0}
  RF_HFE: {position: [-2.7, 2.7], velocity: 40.0, effort: 17.0}
  RF_KFE: {position: [-2.6, -0.05], velocity: 25.8, effort: 26.0}
  LH_HAA: {position: [-0.9, 0.9], velocity: 40.0, effort: 17.0}
  LH_HFE: {position: [-2.7, 2.7], velocity: 40.0, effort: 17.0}
  LH_KFE: {position: [-2.6, -0.05], velocity: 25.8, effort: 26.0}
  RH_HAA: {position: [-0.9, 0.9], velocity: 40.0, effort: 17.0}
  RH_HFE: {position: [-2.7, 2.7], velocity: 40.0, effort: 17.0}
  RH_KFE: {position: [-2.6, -0.05], velocity: 25.8, effort: 26.0}

# One CAN bus per leg. joint angle = direction * (motor angle - zero_offset).
motors:
  LF_HAA: {bus: 0, id: 1, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  LF_HFE: {bus: 0, id: 2, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  LF_KFE: {bus: 0, id: 3, model: mini-cheetah-knee, direction: 1, zero_offset: 0.0}
  RF_HAA: {bus: 1, id: 1, model: mini-cheetah, direction: -1, zero_offset: 0.0}
  RF_HFE: {bus: 1, id: 2, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  RF_KFE: {bus: 1, id: 3, model: mini-cheetah-knee, direction: 1, zero_offset: 0.0}
  LH_HAA: {bus: 2, id: 1, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  LH_HFE: {bus: 2, id: 2, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  LH_KFE: {bus: 2, id: 3, model: mini-cheetah-knee, direction: 1, zero_offset: 0.0}
  RH_HAA: {bus: 3, id: 1, model: mini-cheetah, direction: -1, zero_offset: 0.0}
  RH_HFE: {bus: 3, id: 2, model: mini-cheetah, direction: 1, zero_offset: 0.0}
  RH_KFE: {bus: 3, id: 3, model: mini-cheetah-knee, direction: 1, zero_offset: 0.0}

# The IMU has a bus of its own: a leg bus carries its three motors at 75 % of 1 Mbit/s at 1 kHz.
imu: {bus: 4}

# Gait cycles for this robot in place of config/gaits.yaml's. At the shared 0.5 s the flying
# trot's stance stroke at 1.5 m/s is 0.3 m, most of what these legs reach, and the m9 fell at
# 1.45-1.55 m/s; at 0.35 s it holds 1.5 m/s and more. Its bound passed 16 of 16 runs at 0.55 s,
# against 2 of 8 at 0.5 s (it bounced off its front legs) and 4 of 8 at 0.6 s (the longer stroke
# straightened the front knees as the base rose).
gait_cycles:
  flying_trot: 0.35
  bound: 0.55

# The m9 was tuned with the a30's gains, and its scenarios pass with them: kept here in place of
# the scaled defaults (for its legs and 8.95 kg: swing height 0.059 m, stand-up 1.71 s,
# stiffnesses ×1.36, contact at 9 N), which have not been through its HIL suite. The touch-down
# search is the scaled one (1.71 m/s, 0.110 m): config/sweeps/step_down.yaml measured it.
gains:
  swing_height: 0.08
  stand_up_time: 2.0
  contact_force: 30.0
  base_kp: [100.0, 100.0, 150.0]
  base_kd: [20.0, 20.0, 25.0]
  orientation_kp: [150.0, 150.0, 80.0]
  orientation_kd: [25.0, 25.0, 18.0]
  swing_kp: 600.0
  swing_kd: 50.0
  friction: 0.6

# What `pronk-bringup calibrate` reads the zero offsets in: the robot on its calibration jig,
# each leg in a cradle that holds its hip at 0, its thigh at 0.8 rad and its knee at -1.6 rad.
calibration:
  joint_positions:
    LF: [0.0, 0.8, -1.6]
    RF: [0.0, 0.8, -1.6]
    LH: [0.0, 0.8, -1.6]
    RH: [0.0, 0.8, -1.6]
  tolerance: 0.01   # rad: how closely the cradles hold each joint
