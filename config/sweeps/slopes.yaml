description: >
  Trotting up (positive) and down (negative) slopes from a stand on them, ten seeds per point on
  both robots; the ground's friction 0.8.
scenarios: [slope10]
robots: [a30, m9]
parameters:
  slope_deg: [-15, -10, 10, 15]
seeds: {from: 1, to: 10, step: 1}
