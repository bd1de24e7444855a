description: Flat ground, and 0.6 m ahead (+x) a 7.3 cm high platform (15 % of the a30's base height) the robot walks up onto.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
  - {box: {center: [2.6, 0, 0.0365], size: [4.0, 4.0, 0.073]}, friction: 0.8}
start: {position: [0, 0, -1]}   # z < 0: the nominal height above the ground
