description: Pace (the legs of one side together) at 0.3 m/s.
robots: [a30, m9]
world: flat
duration: 12
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: pace}
  - {at: 3.5, vx: 0.3}
criteria:
  no_fall: true
  min_distance: 1.5
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
