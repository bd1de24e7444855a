# Gaits as data (docs/method.md, gaits): a cycle duration and, per leg, the phases in [0, 1) of the
# cycle at which it lifts off and touches down (its swing runs from lift_off to touch_down,
# wrapping around 1). Legs are named by role (front_left, front_right, hind_left, hind_right),
# which each robot config gives its legs, so the file serves robots whatever their makers call
# them. full_stance_min: the shortest all-feet-down phase inserted when switching gaits, s (the
# longer of the two gaits' own full stance is used when that is longer). A gait starts at phase 0 after a transition's full stance,
# so phase 0 is never a flight.
# stance_length (optional, default 1): default footholds at this fraction of the feet's nominal
# fore-aft distance from the CoM. A bound's pair in stance carries the robot alone; from under the
# hips that would take more friction than the feet have to hold the base level, so they land
# inward.
# foothold_phase (optional, default 0.25): the default foothold is the hip this fraction of the
# stance after touch-down. At 0.5 steady walking centres the stance under the hips and climbs
# steps of 6-8 cm as well or better (40 of 60 runs against 36), but the m9 steps off 12 and 14 cm
# 16 times in 20 (against 20) and 15 of the HIL suite's runs track their command more than 10 %
# worse, 4 better (docs/method.md §4).
# The bound keeps the hip at touch-down: its pairs, placed by stance_length, fell at 0.5.
# swing_height (optional, default 1): the swings' apex, of the robot's swing height (its gains').
# The bound's pair lifts together in 0.2 s: on the a30 at 0.1 m it fell in 2 of 7 runs, at 0.08 in
# none (docs/method.md §5).
gaits:
  stand:        {cycle: 1.0,  legs: {}}
  static_walk:  {cycle: 1.6,  legs: {hind_left: [0.00, 0.20], front_left: [0.25, 0.45], hind_right: [0.50, 0.70], front_right: [0.75, 0.95]}}
  walking_trot: {cycle: 0.8,  legs: {front_left: [0.00, 0.35], hind_right: [0.00, 0.35], front_right: [0.50, 0.85], hind_left: [0.50, 0.85]}}
  trot:         {cycle: 0.5,  legs: {front_left: [0.00, 0.50], hind_right: [0.00, 0.50], front_right: [0.50, 0.00], hind_left: [0.50, 0.00]}}
  flying_trot:  {cycle: 0.5,  legs: {front_left: [0.10, 0.70], hind_right: [0.10, 0.70], front_right: [0.60, 0.20], hind_left: [0.60, 0.20]}}
  pace:         {cycle: 0.6,  legs: {front_left: [0.00, 0.50], hind_left: [0.00, 0.50], front_right: [0.50, 0.00], hind_right: [0.50, 0.00]}}
  bound:        {cycle: 0.5,  legs: {front_left: [0.00, 0.40], front_right: [0.00, 0.40], hind_left: [0.50, 0.90], hind_right: [0.50, 0.90]}, stance_length: 0.75, foothold_phase: 0.0, swing_height: 0.8}
  pronk:        {cycle: 0.5,  legs: {front_left: [0.00, 0.30], front_right: [0.00, 0.30], hind_left: [0.00, 0.30], hind_right: [0.00, 0.30]}}
full_stance_min: 0.15
