description: >
  Trotting down a 10 degree slope at 0.3 m/s, from a stand on it. The controller has no map: it
  fits the ground plane through where its feet last stood, tilts the base to it, and puts the ZMP
  rows and the friction pyramids on its normal.
robots: [a30, m9]
world: slope10_down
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
