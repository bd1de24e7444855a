description: Flat ground, and from 0.6 m ahead (+x) rough ground over 5.4 x 4 m, cells of 20 cm whose tops are up to 4.5 cm high (15 % of the m9's base height); friction 0.7.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.7}
  - {rough: {area: [0.6, -2, 6, 2], cell: 0.2, height: 0.045, seed: 1}, friction: 0.7}
start: {position: [0, 0, -1]}   # z < 0: the nominal height above the ground
