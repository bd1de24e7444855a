description: A 100 N, 0.2 s sideways push on the base while trotting at 0.4 m/s.
robots: [a30]   # not the m9: 100 N tips it over whatever its controller does (push_trot_scaled says why)
world: flat
world_overrides:
  disturbances:
    - {start: 8.0, duration: 0.2, force: [0, 100, 0]}
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  no_fall: true
  min_distance: 3.5   # 80 % of the 4.4 m asked for
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
ci: [a30]   # robots in the CI subset (tools/pronk-hil --ci)
