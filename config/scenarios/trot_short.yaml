description: >
  A short trot at 0.4 m/s after the stand-up: the scenario CI runs over real vcan in the VM,
  where code runs many times slower than here.
robots: [a30]
world: flat
duration: 7
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  no_fall: true
  min_distance: 0.8
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
ci: [a30]   # robots in the CI subset (tools/pronk-hil --ci)
