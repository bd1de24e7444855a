# Written by pronk-robot init from build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/solo_description/robots/solo12.urdf.
# Schema: config/robots/README.md. Check every line marked CHECK in the tool's output.
name: solo12
urdf: ../../build/venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/solo_description/robots/solo12.urdf

# Legs in role order; each names its joints hip to foot and its foot link.
legs:
  - {name: FL, role: front_left, joints: [FL_HAA, FL_HFE, FL_KFE], foot: FL_FOOT, contact: {radius: 0.013, centre: [0, 0, 0]}}
  - {name: FR, role: front_right, joints: [FR_HAA, FR_HFE, FR_KFE], foot: FR_FOOT, contact: {radius: 0.013, centre: [0, 0, 0]}}
  - {name: HL, role: hind_left, joints: [HL_HAA, HL_HFE, HL_KFE], foot: HL_FOOT, contact: {radius: 0.013, centre: [0, 0, 0]}}
  - {name: HR, role: hind_right, joints: [HR_HAA, HR_HFE, HR_KFE], foot: HR_FOOT, contact: {radius: 0.013, centre: [0, 0, 0]}}

# Feet under the hips, legs at 80 % of their length.
nominal_stance:
  base_height: 0.269
  joint_positions:
    FL: [0, 0.6435, -1.287]
    FR: [0, 0.6435, -1.287]
    HL: [0, -0.6435, 1.287]
    HR: [0, -0.6435, 1.287]

# The URDF's limits, 0.05 rad inside, within a turn; knees on their side of straight.
joint_limits:
  FL_HAA: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  FL_HFE: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  FL_KFE: {position: [-2.7, -0.05], velocity: 25, effort: 2.7}
  FR_HAA: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  FR_HFE: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  FR_KFE: {position: [-2.7, -0.05], velocity: 25, effort: 2.7}
  HL_HAA: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  HL_HFE: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  HL_KFE: {position: [0.05, 2.7], velocity: 25, effort: 2.7}
  HR_HAA: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  HR_HFE: {position: [-3.092, 3.092], velocity: 25, effort: 2.7}
  HR_KFE: {position: [0.05, 2.7], velocity: 25, effort: 2.7}

# CHECK: buses, ids, directions and zero offsets are placeholders.
motors:
  FL_HAA: {bus: 0, id: 1, model: ak80-6, direction: 1, zero_offset: 0.0}
  FL_HFE: {bus: 0, id: 2, model: ak80-6, direction: 1, zero_offset: 0.0}
  FL_KFE: {bus: 0, id: 3, model: ak80-6, direction: 1, zero_offset: 0.0}
  FR_HAA: {bus: 1, id: 1, model: ak80-6, direction: 1, zero_offset: 0.0}
  FR_HFE: {bus: 1, id: 2, model: ak80-6, direction: 1, zero_offset: 0.0}
  FR_KFE: {bus: 1, id: 3, model: ak80-6, direction: 1, zero_offset: 0.0}
  HL_HAA: {bus: 2, id: 1, model: ak80-6, direction: 1, zero_offset: 0.0}
  HL_HFE: {bus: 2, id: 2, model: ak80-6, direction: 1, zero_offset: 0.0}
  HL_KFE: {bus: 2, id: 3, model: ak80-6, direction: 1, zero_offset: 0.0}
  HR_HAA: {bus: 3, id: 1, model: ak80-6, direction: 1, zero_offset: 0.0}
  HR_HFE: {bus: 3, id: 2, model: ak80-6, direction: 1, zero_offset: 0.0}
  HR_KFE: {bus: 3, id: 3, model: ak80-6, direction: 1, zero_offset: 0.0}

imu: {bus: 4}

# The a30's tuning scaled to this robot (model::scaledGains).
gains:
  swing_height: 0.04655
  stand_up_time: 1.526
  contact_force: 2.5
  touch_down_speed: 1.526
  touch_down_depth: 0.1164
  slip_speed: 0.1526
  base_kp: [171.9, 171.9, 257.8]
  base_kd: [26.22, 26.22, 32.78]
  orientation_kp: [257.8, 257.8, 137.5]
  orientation_kd: [32.78, 32.78, 23.6]
  swing_kp: 1031
  swing_kd: 65.55
  friction: 0.6
