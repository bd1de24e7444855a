description: Trotting blind up a 5 cm step (the controller has no map, only the plane through its last footholds).
robots: [a30, m9]
world: step_up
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
