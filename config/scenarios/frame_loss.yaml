description: Trotting at 0.4 m/s with 5 % of the CAN frames to and from the drivers lost at random.
robots: [a30, m9]
world: flat
world_overrides:
  faults: {frame_loss: 0.05, seed: 3}
duration: 12
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  no_fall: true
  velocity_rms: {max: 0.15, settle: 2.5}
  no_mode: [DAMPING, E_STOP]
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
