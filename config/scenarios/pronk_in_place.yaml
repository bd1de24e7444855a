description: Pronk in place (all four legs together, a flight phase each cycle).
robots: [a30, m9]
world: flat
duration: 10
commands:
  - {at: 0.0, mode: stand}
  - {at: 2.3, mode: walk, gait: pronk}
criteria:
  no_fall: true
  max_tilt: 0.5
  no_mode: [DAMPING, E_STOP]
