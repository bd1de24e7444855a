description: >
  A push while trotting at 0.4 m/s from the front (180: towards -x), the back (0), the left side
  (270: pushed to the right) and the right (90): 100 N for 0.2 s on the a30 (push_trot), the same
  impulse per kilogram, 30 N, on the m9 (push_trot_scaled); ten seeds per point.
scenarios: [push_trot, push_trot_scaled]
parameters:
  push_direction: [0, 90, 180, 270]
seeds: {from: 1, to: 10, step: 1}
