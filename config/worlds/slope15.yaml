description: A 15 degree slope rising towards +x, the robot lying on it (stand-up tests).
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 15}, friction: 0.8}
start: {position: [0, 0, -1], pose: lying}
