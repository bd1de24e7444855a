description: >
  The standing HIL scenario (test/hil): lying on flat ground; the controller stands up (2 s) and
  holds; a 50 N sideways push for 0.2 s at 14 s; the left-front knee's driver dies at 17 s.
physics: {dt: 0.0005}
contact: {stiffness: 1.0e5, damping: 2000}
terrain:
  - {plane: {slope_deg: 0}, friction: 0.8}
start: {pose: lying}
disturbances:
  - {start: 14.0, duration: 0.2, force: [0, 50, 0]}
faults:
  silent_joints: [LF_KFE]
  silent_after: 17.0
