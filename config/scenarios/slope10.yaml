description: >
  Trotting up a 10 degree slope at 0.3 m/s. The controller has no map: it fits the ground plane
  through where its feet last stood, lands the footholds on it and tilts the base to it.
robots: [a30, m9]
world: slope10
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
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
