description: >
  Trotting blind at 0.4 m/s from ground of friction 0.8 onto a patch of 0.2 and off it again (the
  controller is not told: its WBC's friction pyramid is the robot config's, 0.6 on the a30). The
  friction sweep (config/sweeps/friction.yaml) sets the whole ground to one friction instead.
robots: [a30, m9]
world: slippery
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  no_fall: true
  min_distance: 3.5   # 80 % of the 4.4 m asked for
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
