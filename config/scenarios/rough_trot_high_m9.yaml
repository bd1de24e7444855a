description: Trotting blind from flat ground onto rough ground whose cells are up to 4.5 cm (15 % of its base height), the m9.
robots: [m9]
world: rough_high_m9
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
ci: [m9]   # robots in the CI subset (tools/pronk-hil --ci)
