description: >
  Blind steps up: the step's height against pass rate on both robots, ten seeds per point (the
  start within 2 cm and 3 degrees, the commands within 0.1 s, the faults' random streams).
scenarios: [step_up]
robots: [a30, m9]
parameters:
  step_height: {from: 0.02, to: 0.08, step: 0.02}
seeds: {from: 1, to: 10, step: 1}
