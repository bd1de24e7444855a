description: >
  Flat ground, rubber on concrete (friction 0.8), and from 1.2 m ahead (+x) a 1.2 m long patch of
  friction 0.2 (wet tiles; 1 cm thick, so that no foot pressed into it reaches the ground below) across the whole width.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
  - {box: {center: [1.8, 0, 0.005], size: [1.2, 4, 0.01]}, friction: 0.2}
start: {position: [0, 0, -1]}   # z < 0: the nominal height above the ground
