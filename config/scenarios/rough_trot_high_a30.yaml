description: Trotting blind from flat ground onto rough ground whose cells are up to 7.5 cm (15 % of its base height), the a30.
robots: [a30]
world: rough_high_a30
duration: 14
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: trot}
  - {at: 3.0, vx: 0.3}
criteria:
  no_fall: true
  min_distance: 2.0
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
ci: [a30]   # robots in the CI subset (tools/pronk-hil --ci)
