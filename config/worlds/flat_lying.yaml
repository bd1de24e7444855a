description: Flat ground, the robot lying on its belly with its knees folded (stand-up tests).
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
start: {pose: lying}
