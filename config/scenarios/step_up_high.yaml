description: Trotting blind up a 7.3 cm step, the a30 (15 % of its base height; its swing height of 0.1 m clears it).
robots: [a30]
world: step_up_high
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.3}
criteria:
  no_fall: true
  min_distance: 2.0
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
ci: [a30]   # robots in the CI subset (tools/pronk-hil --ci)
