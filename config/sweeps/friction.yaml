description: >
  Blind on slippery ground: the whole ground's friction from 0.8 down to 0.3 (the friction
  parameter sets every patch), and the patch of 0.2 on ground of 0.8 (the scenario as it is: the
  sweep's slippery_patch point), ten seeds per point on both robots.
scenarios: [slippery_trot]
robots: [a30, m9]
parameters:
  friction: [0.8, 0.6, 0.5, 0.4, 0.3]
seeds: {from: 1, to: 10, step: 1}
