description: Trotting sideways at 0.3 m/s.
robots: [a30, m9]
world: flat
duration: 12
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vy: 0.3}
criteria:
  no_fall: true
  velocity_rms: {max: 0.1, settle: 2.5}
  max_tilt: 0.4
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
