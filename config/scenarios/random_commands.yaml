description: >
  60 s of random trotting commands (forward, sideways, turning; a new one every 2-4 s, seeded)
  without a fall.
robots: [a30, m9]
world: flat
duration: 66
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
random_commands: {start: 4.0, end: 64.0, every: [2.0, 4.0], vx: [-0.4, 0.8], vy: [-0.25, 0.25], yaw_rate: [-0.5, 0.5], seed: 7}
criteria:
  no_fall: true
  velocity_rms: {max: 0.25, settle: 2.0}
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
