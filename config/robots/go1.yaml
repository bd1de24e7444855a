# Written by pronk-robot init from build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/go1_description/urdf/go1.urdf.
# Schema: config/robots/README.md. Check every line marked CHECK in the tool's output.
name: go1
urdf: ../../build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/go1_description/urdf/go1.urdf

# Legs in role order; each names its joints hip to foot and its foot link.
legs:
  - {name: FL, role: front_left, joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint], foot: FL_foot}
  - {name: FR, role: front_right, joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint], foot: FR_foot}
  - {name: RL, role: hind_left, joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint], foot: RL_foot}
  - {name: RR, role: hind_right, joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint], foot: RR_foot}

# Feet under the hips, legs at 80 % of their length.
nominal_stance:
  base_height: 0.3608
  joint_positions:
    FL: [0, 0.6435, -1.287]
    FR: [0, 0.6435, -1.287]
    RL: [0, 0.6435, -1.287]
    RR: [0, 0.6435, -1.287]

# The URDF's limits, 0.05 rad inside, within a turn; knees on their side of straight.
joint_limits:
  FL_hip_joint: {position: [-0.813, 0.813], velocity: 30.1, effort: 23.7}
  FL_thigh_joint: {position: [-0.636, 3.092], velocity: 30.1, effort: 23.7}
  FL_calf_joint: {position: [-2.7, -0.938], velocity: 20.06, effort: 35.55}
  FR_hip_joint: {position: [-0.813, 0.813], velocity: 30.1, effort: 23.7}
  FR_thigh_joint: {position: [-0.636, 3.092], velocity: 30.1, effort: 23.7}
  FR_calf_joint: {position: [-2.7, -0.938], velocity: 20.06, effort: 35.55}
  RL_hip_joint: {position: [-0.813, 0.813], velocity: 30.1, effort: 23.7}
  RL_thigh_joint: {position: [-0.636, 3.092], velocity: 30.1, effort: 23.7}
  RL_calf_joint: {position: [-2.7, -0.938], velocity: 20.06, effort: 35.55}
  RR_hip_joint: {position: [-0.813, 0.813], velocity: 30.1, effort: 23.7}
  RR_thigh_joint: {position: [-0.636, 3.092], velocity: 30.1, effort: 23.7}
  RR_calf_joint: {position: [-2.7, -0.938], velocity: 20.06, effort: 35.55}

# CHECK: buses, ids, directions and zero offsets are placeholders.
motors:
  FL_hip_joint: {bus: 0, id: 1, model: ak70-10, direction: 1, zero_offset: 0.0}
  FL_thigh_joint: {bus: 0, id: 2, model: ak70-10, direction: 1, zero_offset: 0.0}
  FL_calf_joint: {bus: 0, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  FR_hip_joint: {bus: 1, id: 1, model: ak70-10, direction: 1, zero_offset: 0.0}
  FR_thigh_joint: {bus: 1, id: 2, model: ak70-10, direction: 1, zero_offset: 0.0}
  FR_calf_joint: {bus: 1, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RL_hip_joint: {bus: 2, id: 1, model: ak70-10, direction: 1, zero_offset: 0.0}
  RL_thigh_joint: {bus: 2, id: 2, model: ak70-10, direction: 1, zero_offset: 0.0}
  RL_calf_joint: {bus: 2, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}
  RR_hip_joint: {bus: 3, id: 1, model: ak70-10, direction: 1, zero_offset: 0.0}
  RR_thigh_joint: {bus: 3, id: 2, model: ak70-10, direction: 1, zero_offset: 0.0}
  RR_calf_joint: {bus: 3, id: 3, model: pronk-d40, direction: 1, zero_offset: 0.0}

imu: {bus: 4}

# The a30's tuning scaled to this robot (model::scaledGains).
gains:
  swing_height: 0.06196
  stand_up_time: 1.76
  contact_force: 13.1
  touch_down_speed: 1.76
  touch_down_depth: 0.1549
  slip_speed: 0.176
  base_kp: [129.1, 129.1, 193.7]
  base_kd: [22.73, 22.73, 28.41]
  orientation_kp: [193.7, 193.7, 103.3]
  orientation_kd: [28.41, 28.41, 20.45]
  swing_kp: 774.6
  swing_kd: 56.81
  friction: 0.6
