description: >
  The push of push_trot scaled to the m9: 30 N for 0.2 s gives its 9 kg the 0.67 m/s of sideways
  velocity that 100 N gives the a30's 30 kg. A steady sideways force F tips a robot about its feet
  once F h > m g w (CoM height h, half the stance width w): at 36 N for the m9, 179 N for the a30.
  100 N is 2.8 times the m9's threshold, so no controller keeps it upright; 30 N is 0.83 of it,
  against 0.56 for 100 N on the a30.
robots: [m9]
world: flat
world_overrides:
  disturbances:
    - {start: 8.0, duration: 0.2, force: [0, 30, 0]}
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
ci: [m9]   # robots in the CI subset (tools/pronk-hil --ci)
