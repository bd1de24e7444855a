description: Static walk (one leg at a time, the ZMP inside a triangle) at 0.2 m/s.
robots: [a30, m9]
world: flat
duration: 16
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: static_walk}
  - {at: 3.0, vx: 0.2}
criteria:
  no_fall: true
  velocity_rms: {max: 0.1, settle: 3.0}
  max_tilt: 0.3
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
