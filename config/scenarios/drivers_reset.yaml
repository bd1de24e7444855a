description: >
  Every driver drops back to rest mode while the robot stands, as after a brown-out: they keep
  answering, with no torque. DAMPING within a few periods naming the first one found, the drivers
  asked back into motor mode, and an operator reset and stand bring the robot up again, without a
  restart.
robots: [a30, m9]
world: flat
world_overrides:
  faults:
    rest_joints: [LF_HAA, LF_HFE, LF_KFE, RF_HAA, RF_HFE, RF_KFE, LH_HAA, LH_HFE, LH_KFE, RH_HAA, RH_HFE, RH_KFE]
    rest_after: 4.0
duration: 12
commands:
  - {at: 0.0, mode: stand}
  - {at: 6.0, mode: reset}
  - {at: 6.5, mode: stand}
criteria:
  mode_reached: {mode: DAMPING, after: 4.0, before: 4.012, reason: "driver out of motor mode"}
  final_mode: STAND
ci: [a30]
