description: >
  Gait transitions at walking pace: stand, static walk, trot, flying trot, back to trot, static
  walk and stand; each switch at a cycle boundary through a full-stance phase.
robots: [a30, m9]
world: flat
duration: 24
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: static_walk, vx: 0.1}
  - {at: 8.0, gait: trot, vx: 0.3}
  - {at: 12.0, gait: flying_trot, vx: 0.5}
  - {at: 16.0, gait: trot, vx: 0.3}
  - {at: 19.0, gait: static_walk, vx: 0.1}
  - {at: 22.5, mode: stand}
criteria:
  no_fall: true
  max_tilt: 0.4
  min_distance: 3.0
  no_mode: [DAMPING, E_STOP]
  final_mode: STAND
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
