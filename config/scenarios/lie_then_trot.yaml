description: >
  Ten seconds lying in PASSIVE (motors off, only the IMU to go by), then the stand-up and a trot:
  the base estimate must be as good as after a stand-up at once, its height and velocity against
  the emulator's truth.
robots: [a30, m9]
world: flat_lying
duration: 16
commands:
  - {at: 10.0, mode: stand}
  - {at: 12.3, mode: walk, gait: trot}
  - {at: 13.0, vx: 0.3}
criteria:
  no_fall: true
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
  estimator_height_error: 0.06   # m: what a stand-up at once gives (a30 1.5 cm, m9 4.9 cm)
  estimator_velocity_rms: 0.05
ci: [a30]   # robots in the CI subset (tools/pronk-hil --ci)
