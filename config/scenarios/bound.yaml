description: Bound (front pair, then hind pair) at 0.5 m/s.
robots: [a30, m9]
world: flat
duration: 12
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: bound}
  - {at: 3.5, vx: 0.5}
criteria:
  no_fall: true
  min_distance: 2.0
  max_tilt: 0.6
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
