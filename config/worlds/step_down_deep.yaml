description: The robot stands on a 14 cm high platform (29 % of the a30's base height) whose edge is 0.6 m ahead (+x); beyond it, flat ground.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
  - {box: {center: [-1.4, 0, 0.07], size: [4.0, 4.0, 0.14]}, friction: 0.8}
start: {position: [0, 0, -1]}   # z < 0: the nominal height above the platform
