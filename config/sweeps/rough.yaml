description: >
  Blind rough ground: the cells' height against pass rate on both robots, ten seeds per point (the
  seed also draws the cells).
scenarios: [rough_trot]
robots: [a30, m9]
parameters:
  rough_height: [0.02, 0.03, 0.045, 0.06, 0.075]
seeds: {from: 1, to: 10, step: 1}
