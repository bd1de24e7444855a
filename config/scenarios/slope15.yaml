description: >
  Lying on a 15 degree slope, the stand-up on it, then trotting up it at 0.3 m/s. STAND holds
  the base tilted to the plane through the feet (held level, the a30's stand drove a joint into
  its limit); walking, the planner fits the plane where the feet last stood, and the ZMP rows and
  the friction pyramids stand on its normal.
robots: [a30, m9]
world: slope15
duration: 16
commands:
  - {at: 0.0, mode: stand}
  - {at: 4.3, mode: walk, gait: trot}
  - {at: 5.0, vx: 0.3}
criteria:
  no_fall: true
  min_distance: 2.0
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
