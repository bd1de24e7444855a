description: >
  Blind steps up: the step's height against pass rate on both robots, ten seeds per point (the
  start within 2 cm and 3 degrees, the commands within 0.1 s, the faults' random streams).
scenarios: [step_up]
robots: [a30, m9]
parameters:
  step_height: [0.02, 0.04, 0.045, 0.06, 0.073, 0.08]   # 0.045 and 0.073: 15 % of the m9's and the a30's base height
seeds: {from: 1, to: 10, step: 1}
