description: Flat ground, and 0.6 m ahead (+x) a 5 cm high platform the robot walks up onto.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
  - {box: {center: [2.6, 0, 0.025], size: [4.0, 4.0, 0.05]}, friction: 0.8}
start: {position: [0, 0, -1]}   # z < 0: the nominal height above the ground
