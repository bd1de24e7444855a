description: >
  Trotting at 0.5 m/s with the CoM 8 cm below its nominal height (0.36 m asked for, 0.44 m
  nominal): a stance further from the one the planner's geometry is measured at.
robots: [a30]
world: flat
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, height: 0.36}
  - {at: 4.0, vx: 0.5}
criteria:
  no_fall: true
  velocity_rms: {max: 0.15, settle: 2.5}
  max_tilt: 0.4
  no_mode: [DAMPING, E_STOP]
ci: []   # not in the CI subset: its figures are issue 22's before and after
