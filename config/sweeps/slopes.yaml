description: Trotting up and down slopes from a stand on them, against the slope and the ground's friction.
scenarios: [slope10]
robots: [a30, m9]
parameters:
  slope_deg: [-15, -10, -5, 5, 10, 15]
  friction: [0.8, 0.6, 0.5]
seeds: [1, 2, 3]
