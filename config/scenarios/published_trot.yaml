description: >
  Published robots as their makers ship their URDFs (example-robot-data, installed by the set-up),
  each configured by pronk-robot init with only the options README "Adding your robot" lists:
  from lying, the stand-up, then a trot at 0.5 m/s.
robots: [anymal_b, go1, solo12]
world: flat_lying
duration: 10
commands:
  - {at: 0.0, mode: stand}
  - {at: 3.0, mode: walk, gait: trot}
  - {at: 3.5, vx: 0.5}
criteria:
  no_fall: true
  no_mode: [DAMPING, E_STOP]
  final_mode: LOCOMOTION
  min_distance: 2.5   # m: 80 % of the 3.1 m asked for (6.5 s at 0.5 m/s, less the 1 m/s² ramp)
ci: [go1]   # robots in the CI subset (tools/pronk-hil --ci)
