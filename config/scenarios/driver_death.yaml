description: >
  The left-front knee's driver dies mid-trot: DAMPING within a few periods, and the robot sinks
  down without driving any joint into its limits.
robots: [a30, m9]
world: flat
world_overrides:
  faults: {silent_joints: [LF_KFE], silent_after: 7.0}
duration: 10
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.4}
criteria:
  mode_reached: {mode: DAMPING, after: 7.0, before: 7.012, reason: "motor lost: no reply"}
  hard_stop_speed: 1.5      # rad/s: the powered joints do not slam into their stops
ci: [a30, m9]   # robots in the CI subset (tools/pronk-hil --ci)
