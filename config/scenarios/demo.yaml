description: >
  The demo (tools/pronk demo): stand up, a static walk, a trot forward, sideways and turning,
  faster, and back to a stand.
robots: [a30]
world: flat
duration: 26
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: static_walk, vx: 0.15}
  - {at: 8.0, gait: trot, vx: 0.4}
  - {at: 12.0, vx: 0.3, vy: 0.2}
  - {at: 15.0, vx: 0.3, vy: 0.0, yaw_rate: 0.5}
  - {at: 18.0, vx: 0.8, yaw_rate: 0.0}
  - {at: 22.0, vx: 0.0}
  - {at: 24.0, mode: stand}
criteria:
  no_fall: true
  max_tilt: 0.4
  min_distance: 4.0
  no_mode: [DAMPING, E_STOP]
  final_mode: STAND
