description: >
  Trotting forward at 1 m/s while turning at 1 rad/s: a 1 m circle. The heading-frame velocity
  and the yaw rate are judged, so a planner whose path and footholds disagree about the turn
  shows as lateral drift and a yaw-rate error. The m9 is not asked: at its size this is past
  its reach, and it falls (it did before the exact turn too).
robots: [a30]
world: flat
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.5}
  - {at: 5.0, vx: 1.0, yaw_rate: 1.0}
criteria:
  no_fall: true
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
ci: []   # not in the CI subset: its figures are issue 22's before and after
