# ANYmal-class quadruped, about 30 kg, 40 N·m / 12 rad/s joints (figures in tools/gen-quadruped-urdf).
# Schema: config/robots/README.md
name: pronk-a30
urdf: a30.urdf

# Each leg's role is what the gaits call it. Legs in role order, and within each leg the joint
# order (hip to foot), define q_j.
legs:
  - {name: LF, role: front_left, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, role: front_right, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
  - {name: LH, role: hind_left, joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_FOOT}
  - {name: RH, role: hind_right, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}

nominal_stance:
  base_height: 0.484
  joint_positions:
    LF: [0.0, 0.6, -1.2]
    RF: [0.0, 0.6, -1.2]
    LH: [0.0, 0.6, -1.2]
    RH: [0.0, 0.6, -1.2]

# The controller's limits: inside the URDF's hard limits.
joint_limits:
  LF_HAA: {position: [-0.7, 0.7], velocity: 12.0, effort: 40.0}
  LF_HFE: {position: [-2.7, 2.7], velocity: 12.0, effort: 40.0}
  LF_KFE: {position: [-2.7, -0.05], velocity: 12.0, effort: 40.0}
  RF_HAA: {position: [-0.7, 0.7], velocity: 12.0, effort: 40.0}
  RF_HFE: {position: [-2.7, 2.7], velocity: 12.0, effort: 40.0}
  RF_KFE: {position: [-2.7, -0.05], velocity: 12.0, effort: 40.0}
  LH_HAA: {position: [-0.7, 0.7], velocity: 12.0, effort: 40.0}
  LH_HFE: {position: [-2.7, 2.7], velocity: 12.0, effort: 40.0}
  LH_KFE: {position: [-2.7, -0.05], velocity: 12.0, effort: 40.0}
  RH_HAA: {position: [-0.7, 0.7], velocity: 12.0, effort: 40.0}
  RH_HFE: {position: [-2.7, 2.7], velocity: 12.0, effort: 40.0}
  RH_KFE: {position: [-2.7, -0.05], velocity: 12.0, effort: 40.0}

# One CAN bus per leg. joint angle = direction * (motor angle - zero_offset).
motors:
  LF_HAA: {bus: 0, id: 1, model: pronk-d40, direction: 1, zero_offset: 0.0}
  LF_HFE: {bus: 0, id: 2, model: pronk-d40, direction: 1, zero_offset: 0.0}
  LF_KFE: {bus: 0, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RF_HAA: {bus: 1, id: 1, model: pronk-d40, direction: -1, zero_offset: 0.0}
  RF_HFE: {bus: 1, id: 2, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RF_KFE: {bus: 1, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  LH_HAA: {bus: 2, id: 1, model: pronk-d40, direction: 1, zero_offset: 0.0}
  LH_HFE: {bus: 2, id: 2, model: pronk-d40, direction: 1, zero_offset: 0.0}
  LH_KFE: {bus: 2, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RH_HAA: {bus: 3, id: 1, model: pronk-d40, direction: -1, zero_offset: 0.0}
  RH_HFE: {bus: 3, id: 2, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RH_KFE: {bus: 3, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}

# The IMU has a bus of its own: a leg bus carries its three motors at 75 % of 1 Mbit/s at 1 kHz.
imu: {bus: 4}

# What `pronk-bringup calibrate` reads the zero offsets in: the robot on its calibration jig,
# each leg in a cradle that holds its hip at 0, its thigh at 0.8 rad and its knee at -1.6 rad.
calibration:
  joint_positions:
    LF: [0.0, 0.8, -1.6]
    RF: [0.0, 0.8, -1.6]
    LH: [0.0, 0.8, -1.6]
    RH: [0.0, 0.8, -1.6]
  tolerance: 0.01   # rad: how closely the cradles hold each joint

# Its gains are the scaled defaults (the a30 is their reference robot) but for the swing's apex:
# at 0.08 m a front foot that came down against the riser of a 7.3 cm step (15 % of its base
# height) swung into it again and again, and the a30 climbed it in 7 of 10 runs; at 0.1 m in 10.
# The bound's swings are lower (config/gaits.yaml).
gains:
  swing_height: 0.10
