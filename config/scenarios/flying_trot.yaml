description: >
  Flying trot (a flight phase between the diagonal pairs) accelerating to 1.5 m/s and more (the
  method's best on the real ANYmal: 1.2 m/s).
robots: [a30, m9]
world: flat
duration: 16
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, gait: flying_trot, vx: 0.5}
  - {at: 6.0, vx: 1.0}
  - {at: 9.0, vx: 1.6}
criteria:
  no_fall: true
  top_speed: 1.5
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
