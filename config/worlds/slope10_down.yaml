description: A 10 degree slope falling towards +x, starting under the robot.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: -10}, friction: 0.8}
start: {position: [0, 0, -1]}
