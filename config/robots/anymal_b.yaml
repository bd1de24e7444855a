# Written by pronk-robot init from build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/anymal_b_simple_description/robots/anymal.urdf.
# Schema: config/robots/README.md. Check every line marked CHECK in the tool's output.
name: anymal_b
urdf: ../../build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/anymal_b_simple_description/robots/anymal.urdf

# Legs in role order; each names its joints hip to foot and its foot link.
legs:
  - {name: LF, role: front_left, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, role: front_right, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
  - {name: LH, role: hind_left, joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_FOOT}
  - {name: RH, role: hind_right, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}

# Feet under the hips, legs at 80 % of their length.
nominal_stance:
  base_height: 0.4825
  joint_positions:
    LF: [0, 0.7346, -0.9731]
    RF: [0, 0.7346, -0.9731]
    LH: [0, -0.7346, 0.9731]
    RH: [0, -0.7346, 0.9731]

# The URDF's limits, 0.05 rad inside, within a turn; knees on their side of straight.
joint_limits:
  LF_HAA: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  LF_HFE: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  LF_KFE: {position: [-2.376, 0.2738], velocity: 15, effort: 65}
  RF_HAA: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  RF_HFE: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  RF_KFE: {position: [-2.376, 0.2738], velocity: 15, effort: 65}
  LH_HAA: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  LH_HFE: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  LH_KFE: {position: [-0.2738, 2.376], velocity: 15, effort: 65}
  RH_HAA: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  RH_HFE: {position: [-3.092, 3.092], velocity: 15, effort: 65}
  RH_KFE: {position: [-0.2738, 2.376], velocity: 15, effort: 65}

# CHECK: buses, ids, directions and zero offsets are placeholders.
motors:
  LF_HAA: {bus: 0, id: 1, model: ak10-9, direction: 1, zero_offset: 0.0}
  LF_HFE: {bus: 0, id: 2, model: ak10-9, direction: 1, zero_offset: 0.0}
  LF_KFE: {bus: 0, id: 3, model: ak10-9, direction: 1, zero_offset: 0.0}
  RF_HAA: {bus: 1, id: 1, model: ak10-9, direction: 1, zero_offset: 0.0}
  RF_HFE: {bus: 1, id: 2, model: ak10-9, direction: 1, zero_offset: 0.0}
  RF_KFE: {bus: 1, id: 3, model: ak10-9, direction: 1, zero_offset: 0.0}
  LH_HAA: {bus: 2, id: 1, model: ak10-9, direction: 1, zero_offset: 0.0}
  LH_HFE: {bus: 2, id: 2, model: ak10-9, direction: 1, zero_offset: 0.0}
  LH_KFE: {bus: 2, id: 3, model: ak10-9, direction: 1, zero_offset: 0.0}
  RH_HAA: {bus: 3, id: 1, model: ak10-9, direction: 1, zero_offset: 0.0}
  RH_HFE: {bus: 3, id: 2, model: ak10-9, direction: 1, zero_offset: 0.0}
  RH_KFE: {bus: 3, id: 3, model: ak10-9, direction: 1, zero_offset: 0.0}

imu: {bus: 4}

# The a30's tuning scaled to this robot (model::scaledGains).
gains:
  swing_height: 0.0853
  stand_up_time: 2.065
  contact_force: 30.47
  touch_down_speed: 2.065
  touch_down_depth: 0.2133
  slip_speed: 0.2065
  base_kp: [93.78, 93.78, 140.7]
  base_kd: [19.37, 19.37, 24.21]
  orientation_kp: [140.7, 140.7, 75.03]
  orientation_kd: [24.21, 24.21, 17.43]
  swing_kp: 562.7
  swing_kd: 48.42
  friction: 0.6
