description: >
  Trot on flat ground: 0.5 m/s, then 1.0 m/s, velocity tracking within 0.1 m/s RMS (the method's
  published figure on the real ANYmal under random commands: 0.23 m/s).
robots: [a30, m9]
world: flat
duration: 20
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.5, vx: 0.5}
  - {at: 9.0, vx: 1.0}
criteria:
  no_fall: true
  velocity_rms: {max: 0.1, settle: 2.5}   # judged from 2.5 s after each change of command
  max_tilt: 0.4
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
