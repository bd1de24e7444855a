description: Trotting on the spot while turning at 0.6 rad/s, then turning while walking forward at 0.3 m/s.
robots: [a30, m9]
world: flat
duration: 16
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, yaw_rate: 0.6}
  - {at: 9.0, vx: 0.3, yaw_rate: 0.6}
criteria:
  no_fall: true
  yaw_rate_rms: 0.1
  velocity_rms: {max: 0.1, settle: 2.5}
  max_tilt: 0.4
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
