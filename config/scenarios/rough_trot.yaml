description: Trotting blind from flat ground onto rough ground of 3 cm cells (no map, only the plane through the last footholds).
robots: [a30, m9]
world: rough_ahead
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
